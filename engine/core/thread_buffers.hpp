#pragma once
// Per-thread force and torque buffers for the parallel pair loop (no atomics): thread t owns
// rows [begin(t), end(t)) of the half neighbour list and scatters its pairs' reactions into
// its own arrays, which reduce_into() then sums in thread order.
#include <vector>

#include "core/neighbour_list.hpp"
#include "core/particles.hpp"

namespace jamlab {

class ThreadBuffers {
 public:
  explicit ThreadBuffers(int threads) : threads_(threads < 1 ? 1 : threads) {}

  int threads() const { return threads_; }
  // Splits the rows by pair count and zeroes the buffers; called once per force evaluation.
  void prepare(const NeighbourList& nl, std::size_t n, bool with_torque);
  // The two halves of prepare() for a caller already inside a parallel region: split() once
  // per neighbour-list build (serially), zero(t) by thread t before it accumulates.
  void split(const NeighbourList& nl, std::size_t n, bool with_torque);
  void zero(int t);
  // Whether split() has run for this list build and particle count.
  bool split_for(const NeighbourList& nl, std::size_t n) const {
    return split_builds_ == nl.builds() && split_n_ == n && !bounds_.empty();
  }
  // Sum over the buffers of particle i's force (and torque), in thread order.
  Vec3 force_sum(std::size_t i) const {
    Vec3 f = force_[0][i];
    for (int t = 1; t < threads_; ++t) f += force_[t][i];
    return f;
  }
  Vec3 torque_sum(std::size_t i) const {
    Vec3 q = torque_[0][i];
    for (int t = 1; t < threads_; ++t) q += torque_[t][i];
    return q;
  }
  std::size_t begin(int t) const { return bounds_[t]; }
  std::size_t end(int t) const { return bounds_[t + 1]; }
  Vec3* force(int t) { return force_[t].data(); }
  Vec3* torque(int t) { return torque_.empty() ? nullptr : torque_[t].data(); }
  // Inside the parallel region: each thread sums a slice of the particles over all buffers.
  void reduce_into(Particles& p, bool with_torque);

 private:
  int threads_;
  std::vector<std::size_t> bounds_;
  std::vector<std::vector<Vec3>> force_, torque_;
  long split_builds_ = -1;
  std::size_t split_n_ = 0;
};

}  // namespace jamlab
