#include "core/thread_buffers.hpp"

#include <algorithm>

namespace jamlab {

namespace {
constexpr std::uint32_t kNoSlot = 0xffffffffu;
// Pairs of a thread that reads ghosts, against the last thread's: its gather and arithmetic
// read the ghosts' lines from the other core, so an even split left the last thread waiting
// at the barrier (two threads, N = 1e4: 0.48 of the pairs was fastest, docs/performance.md).
constexpr double kReaderShare = 0.92;
}  // namespace

void ThreadBuffers::split(const NeighbourList& nl, const Particles& p) {
  const std::size_t n = p.size();
  bounds_.assign(threads_ + 1, n);
  bounds_[0] = 0;
  ghosts_ = n < kGhostsBelow;
  const double share = ghosts_ ? kReaderShare : 1.0;
  const double pairs = static_cast<double>(nl.pairs());
  const double weights = (threads_ - 1) * share + 1;
  std::size_t i = 0;
  for (int t = 1; t < threads_; ++t) {
    const double target = pairs * t * share / weights;
    while (i < n && nl.row_start[i] < target) ++i;
    bounds_[t] = i;
  }
  for (auto& sources : ghost_sources_) sources.clear();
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
    const std::size_t slots = s.target.size();
    s.force.resize(slots), s.torque.resize(slots);
    if (!ghosts_) continue;
    s.ghost_pos.resize(slots), s.ghost_radius.resize(slots), s.ghost_vel.resize(slots);
    s.ghost_omega.resize(slots);
    // Indexed by list pair, as the list is; only the thread's own rows are filled.
    s.remap.resize(nl.row_start[own_end]);
    for (std::uint32_t k = nl.row_start[begin(t)]; k < nl.row_start[own_end]; ++k) {
      const std::uint32_t j = nl.neighbour[k];
      s.remap[k] = j < own_end ? j : kGhost | s.slot_of[j - own_end];
    }
    for (std::uint32_t m = 0; m < slots; ++m) {
      s.ghost_radius[m] = p.radius[s.target[m]];
      int owner = t + 1;
      while (s.target[m] >= end(owner)) ++owner;
      ghost_sources_[owner].push_back({static_cast<std::uint32_t>(t), m, s.target[m]});
    }
  }
  split_builds_ = nl.builds();
  split_n_ = n;
}

SpillSink ThreadBuffers::sink(int t) {
  Spills& s = spill_[t];
  SpillSink sink{static_cast<std::uint32_t>(end(t)), s.slot_of.data(), s.force.data(),
                 s.torque.data()};
  if (ghosts_ && !s.target.empty()) {
    sink.remap = s.remap.data();
    sink.ghost_pos = s.ghost_pos.data(), sink.ghost_radius = s.ghost_radius.data();
    sink.ghost_vel = s.ghost_vel.data(), sink.ghost_omega = s.ghost_omega.data();
  }
  return sink;
}

void ThreadBuffers::write_ghosts(const Particles& p, int u, bool tangential) {
  for (const GhostSource& g : ghost_sources_[u]) {
    Spills& s = spill_[g.reader];
    s.ghost_pos[g.slot] = p.pos[g.j];
    if (tangential) s.ghost_vel[g.slot] = p.vel[g.j], s.ghost_omega[g.slot] = p.omega[g.j];
  }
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
