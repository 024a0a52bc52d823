#pragma once
// How the threads share the pair loop without atomics. Thread t owns rows [begin(t), end(t))
// of the half neighbour list, split by pair count, and the same range of particles: it writes
// their forces and torques in place. A pair (i, j) of its rows with j past end(t) belongs to
// another thread's particle; its reaction goes to the thread's spill list instead, which the
// owner of j adds after a barrier, threads in order. A given thread count therefore always
// gives the same bits. Spills are the pairs across range boundaries, a small fraction; full
// per-thread force arrays, zeroed and summed every step, cost more than the pairs themselves
// once the kernel was vectorised, and moved every cache line between the cores.
#include <cstdint>
#include <type_traits>
#include <vector>

#include "core/neighbour_list.hpp"
#include "core/particles.hpp"

namespace jamlab {

// The reaction on particle j [N] (and torque [N m]) of a pair computed by another thread.
struct Spill {
  std::uint32_t j = 0;
  Vec3 force, torque;
};
// The same without torque, for laws without tangential forces: 32 bytes instead of 56, and
// every byte of a spill list crosses between cores once a step.
struct ForceSpill {
  std::uint32_t j = 0;
  Vec3 force;
};
template <bool kTorque>
using SpillFor = std::conditional_t<kTorque, Spill, ForceSpill>;

class ThreadBuffers {
 public:
  explicit ThreadBuffers(int threads)
      : threads_(threads < 1 ? 1 : threads), spill_(threads_), force_spill_(threads_) {}

  int threads() const { return threads_; }
  // Splits the rows by pair count; once per neighbour-list build (serially).
  void split(const NeighbourList& nl, std::size_t n);
  // Whether split() has run for this list build and particle count.
  bool split_for(const NeighbourList& nl, std::size_t n) const {
    return split_builds_ == nl.builds() && split_n_ == n && !bounds_.empty();
  }
  std::size_t begin(int t) const { return bounds_[t]; }
  std::size_t end(int t) const { return bounds_[t + 1]; }
  template <bool kTorque>
  std::vector<SpillFor<kTorque>>* spill(int t) {
    return const_cast<std::vector<SpillFor<kTorque>>*>(&spills_of<kTorque>(t));
  }

  // By thread t, inside the parallel region: zero its particles' forces (and torques)...
  void zero(Particles& p, int t, bool with_torque) const;
  // ...and, after the pair loop and a barrier, add the spills of threads before it that land
  // on its particles, in thread order.
  template <bool kTorque>
  void add_spills(Particles& p, int t) const;

 private:
  template <bool kTorque>
  const std::vector<SpillFor<kTorque>>& spills_of(int t) const {
    if constexpr (kTorque)
      return spill_[t];
    else
      return force_spill_[t];
  }

  int threads_;
  std::vector<std::size_t> bounds_;
  std::vector<std::vector<Spill>> spill_;
  std::vector<std::vector<ForceSpill>> force_spill_;
  long split_builds_ = -1;
  std::size_t split_n_ = 0;
};

}  // namespace jamlab
