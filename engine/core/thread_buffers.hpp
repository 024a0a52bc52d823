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
};

class ThreadBuffers {
 public:
  explicit ThreadBuffers(int threads) : threads_(threads < 1 ? 1 : threads), spill_(threads_) {}

  int threads() const { return threads_; }
  // Splits the rows by pair count and assigns the spill slots; once per neighbour-list build
  // (serially).
  void split(const NeighbourList& nl, std::size_t n);
  // Whether split() has run for this list build and particle count.
  bool split_for(const NeighbourList& nl, std::size_t n) const {
    return split_builds_ == nl.builds() && split_n_ == n && !bounds_.empty();
  }
  std::size_t begin(int t) const { return bounds_[t]; }
  std::size_t end(int t) const { return bounds_[t + 1]; }
  SpillSink sink(int t);

  // By thread t, inside the parallel region: zero its particles' forces (and torques) and its
  // spill sums...
  void zero(Particles& p, int t, bool with_torque);
  // ...and, after the pair loop and a barrier, add the spill sums of threads before it that
  // land on its particles, in thread order.
  void add_spills(Particles& p, int t, bool with_torque) const;

 private:
  struct Spills {
    std::vector<std::uint32_t> target;   // particle of each slot
    std::vector<std::uint32_t> slot_of;  // slot of particle end(t) + m (unused: kNoSlot)
    std::vector<Vec3> force, torque;     // this step's sums per slot
  };

  int threads_;
  std::vector<std::size_t> bounds_;
  std::vector<Spills> spill_;
  long split_builds_ = -1;
  std::size_t split_n_ = 0;
};

}  // namespace jamlab
