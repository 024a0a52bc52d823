#include "core/thread_buffers.hpp"

#include <algorithm>

namespace jamlab {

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
  split_builds_ = nl.builds();
  split_n_ = n;
}

void ThreadBuffers::zero(Particles& p, int t, bool with_torque) const {
  std::fill(p.force.begin() + begin(t), p.force.begin() + end(t), Vec3{});
  if (with_torque) std::fill(p.torque.begin() + begin(t), p.torque.begin() + end(t), Vec3{});
}

template <bool kTorque>
void ThreadBuffers::add_spills(Particles& p, int t) const {
  const std::size_t lo = begin(t), hi = end(t);
  for (int u = 0; u < t; ++u) {
    for (const SpillFor<kTorque>& s : spills_of<kTorque>(u)) {
      if (s.j < lo || s.j >= hi) continue;
      p.force[s.j] += s.force;
      if constexpr (kTorque) p.torque[s.j] += s.torque;
    }
  }
}
template void ThreadBuffers::add_spills<true>(Particles&, int) const;
template void ThreadBuffers::add_spills<false>(Particles&, int) const;

}  // namespace jamlab
