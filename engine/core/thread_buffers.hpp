#pragma once
// How the threads share the pair loop without atomics. Thread t owns rows [begin(t), end(t))
// of the half neighbour list, split by pair count, and the same range of particles: it writes
// their forces and torques in place. A pair (i, j) of its rows with j past end(t) belongs to
// a later thread's particle; its reaction is summed into the thread's spill slot for j, which
// the owner of j adds after a barrier, threads in order. Slots are assigned once per list
// build, in the order the thread's rows first reach each particle, so a given thread count
// always gives the same bits. Spills are the pairs across range boundaries, a small fraction
// of all pairs; full per-thread force arrays, zeroed and summed every step, cost more than
// the pairs themselves once the kernel was vectorised, and moved every cache line between the
// cores. One slot per particle rather than one record per pair: each byte of the spills
// crosses between the cores every step (2.4 pairs per particle cross at 1e4).
//
// Ghosts, as MPI ranks keep them: the later threads' particles that thread t's rows reach are
// read from copies (position, velocity, spin) that their owners write once a step, in slot
// order, before the pair loop (radii once per split). Read in place, those particles' lines moved
// between the cores twice a step, to the reader in its pair loop and back to the owner in its drift
// and kicks, each move a round trip between the cores; the copies move once, packed and in the
// order the reader walks them (docs/performance.md, Two threads).
#include <cstddef>
#include <cstdint>
#include <vector>

#include "core/neighbour_list.hpp"
#include "core/particles.hpp"

namespace jamlab {

// Where one thread's pair loop sums its reactions on later threads' particles.
struct SpillSink {
  std::uint32_t own_end = 0xffffffffu;  // particles from here on belong to later threads
  const std::uint32_t* slot = nullptr;  // slot of particle own_end + m
  Vec3* force = nullptr;                // reaction sums per slot [N]
  Vec3* torque = nullptr;               // torque sums per slot [N m]
  // With ghosts (a thread whose rows reach later threads' particles): the neighbours of its
  // list pairs, indexed as the list's, a later thread's particle given as kGhost | its slot;
  // and the ghost copies per slot.
  const std::uint32_t* remap = nullptr;
  const Vec3* ghost_pos = nullptr;       // [m]
  const double* ghost_radius = nullptr;  // [m]
  const Vec3* ghost_vel = nullptr;       // [m/s], with tangential forces only
  const Vec3* ghost_omega = nullptr;     // [rad/s], the same
};

// Marks a remapped neighbour as a ghost slot; particle counts stay below 2^31.
inline constexpr std::uint32_t kGhost = 0x80000000u;
inline constexpr bool is_ghost(std::uint32_t j) {
  return j & kGhost;
}
// A remapped neighbour's index: its ghost slot if is_ghost(j), else its particle.
inline constexpr std::uint32_t unmarked(std::uint32_t j) {
  return j & ~kGhost;
}
// Ghosts are kept below this many particles. Above it the arrays no longer fit the cores'
// caches, the pair loop prefetches its partners anyway (pair_kernel.hpp), and ghosts cost two
// threads 2 to 3 % at 1e5 (docs/performance.md).
inline constexpr std::size_t kGhostsBelow = 50000;

class ThreadBuffers {
 public:
  explicit ThreadBuffers(int threads)
      : threads_(threads < 1 ? 1 : threads), spill_(threads_), ghost_sources_(threads_) {}

  int threads() const { return threads_; }
  // Splits the rows of p's list by pair count (with ghosts, a thread that reads them takes a
  // little less than the last) and assigns the spill slots and ghosts, whose radii it copies:
  // they do not change within a list build. Once per neighbour-list build (serially).
  void split(const NeighbourList& nl, const Particles& p);
  // Whether split() has run for this list build and particle count.
  bool split_for(const NeighbourList& nl, std::size_t n) const {
    return split_builds_ == nl.builds() && split_n_ == n && !bounds_.empty();
  }
  std::size_t begin(int t) const { return bounds_[t]; }
  std::size_t end(int t) const { return bounds_[t + 1]; }
  SpillSink sink(int t);
  // Whether this split keeps ghosts (below kGhostsBelow particles).
  bool keeps_ghosts() const { return ghosts_; }

  // By thread t, inside the parallel region: zero its particles' forces (and torques) and its
  // spill sums...
  void zero(Particles& p, int t, bool with_torque);
  // ...and, after the pair loop and a barrier, add the spill sums of threads before it that
  // land on its particles, in thread order.
  void add_spills(Particles& p, int t, bool with_torque) const;
  // By thread u, inside the parallel region, before the pair loop and a barrier: the ghost
  // copies of its particles' positions for the threads before it, from the current state, and
  // with tangential forces, the only ones that read them, their velocities and spins.
  void write_ghosts(const Particles& p, int u, bool tangential);

 private:
  struct Spills {
    std::vector<std::uint32_t> target;   // particle of each slot
    std::vector<std::uint32_t> slot_of;  // slot of particle end(t) + m (unused: kNoSlot)
    std::vector<Vec3> force, torque;     // this step's sums per slot
    std::vector<std::uint32_t> remap;    // the thread's neighbours, ghosts as kGhost | slot
    std::vector<Vec3> ghost_pos, ghost_vel, ghost_omega;
    std::vector<double> ghost_radius;
  };
  // A ghost that thread `owner` writes: slot `slot` of thread `reader`, copy of particle j.
  struct GhostSource {
    std::uint32_t reader, slot, j;
  };

  int threads_;
  std::vector<std::size_t> bounds_;
  std::vector<Spills> spill_;
  std::vector<std::vector<GhostSource>> ghost_sources_;  // per owner thread
  bool ghosts_ = false;                                  // this split keeps ghosts
  long split_builds_ = -1;
  std::size_t split_n_ = 0;
};

}  // namespace jamlab
