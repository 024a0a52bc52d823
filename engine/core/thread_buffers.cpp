#include "core/thread_buffers.hpp"

#include <algorithm>

namespace jamlab {

namespace {
constexpr std::uint32_t kNoSlot = 0xffffffffu;
}

void ThreadBuffers::split(const NeighbourList& nl, std::size_t n) {
  bounds_.assign(threads_ + 1, n);
  bounds_[0] = 0;
  const std::size_t pairs = nl.pairs();
  std::size_t i = 0;
  for (int t = 1; t < threads_; ++t) {
    const std::size_t target = pairs * t / threads_;
    while (i < n && nl.row_start[i] < target) ++i;
    bounds_[t] = i;
  }
  for (int t = 0; t < threads_; ++t) {
    Spills& s = spill_[t];
    const std::size_t own_end = end(t);
    s.target.clear();
    s.slot_of.assign(n - own_end, kNoSlot);
    for (std::uint32_t k = nl.row_start[begin(t)]; k < nl.row_start[own_end]; ++k) {
      const std::uint32_t j = nl.neighbour[k];
      if (j < own_end || s.slot_of[j - own_end] != kNoSlot) continue;
      s.slot_of[j - own_end] = static_cast<std::uint32_t>(s.target.size());
      s.target.push_back(j);
    }
    s.force.resize(s.target.size());
    s.torque.resize(s.target.size());
  }
  split_builds_ = nl.builds();
  split_n_ = n;
}

SpillSink ThreadBuffers::sink(int t) {
  Spills& s = spill_[t];
  return {static_cast<std::uint32_t>(end(t)), s.slot_of.data(), s.force.data(), s.torque.data()};
}

void ThreadBuffers::zero(Particles& p, int t, bool with_torque) {
  std::fill(p.force.begin() + begin(t), p.force.begin() + end(t), Vec3{});
  std::fill(spill_[t].force.begin(), spill_[t].force.end(), Vec3{});
  if (with_torque) {
    std::fill(p.torque.begin() + begin(t), p.torque.begin() + end(t), Vec3{});
    std::fill(spill_[t].torque.begin(), spill_[t].torque.end(), Vec3{});
  }
}

void ThreadBuffers::add_spills(Particles& p, int t, bool with_torque) const {
  const std::size_t lo = begin(t), hi = end(t);
  for (int u = 0; u < t; ++u) {
    const Spills& s = spill_[u];
    for (std::size_t m = 0; m < s.target.size(); ++m) {
      const std::uint32_t j = s.target[m];
      if (j < lo || j >= hi) continue;
      p.force[j] += s.force[m];
      if (with_torque) p.torque[j] += s.torque[m];
    }
  }
}

}  // namespace jamlab
