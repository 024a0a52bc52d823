#include "core/thread_buffers.hpp"

#include <omp.h>

#include <algorithm>

namespace jamlab {

void ThreadBuffers::split(const NeighbourList& nl, std::size_t n, bool with_torque) {
  bounds_.assign(threads_ + 1, n);
  bounds_[0] = 0;
  const std::size_t pairs = nl.pairs();
  std::size_t i = 0;
  for (int t = 1; t < threads_; ++t) {
    const std::size_t target = pairs * t / threads_;
    while (i < n && nl.row_start[i] < target) ++i;
    bounds_[t] = i;
  }
  force_.resize(threads_);
  for (auto& f : force_) f.resize(n);
  if (with_torque) {
    torque_.resize(threads_);
    for (auto& q : torque_) q.resize(n);
  }
  split_builds_ = nl.builds();
  split_n_ = n;
}

void ThreadBuffers::zero(int t) {
  std::fill(force_[t].begin(), force_[t].end(), Vec3{});
  if (!torque_.empty()) std::fill(torque_[t].begin(), torque_[t].end(), Vec3{});
}

void ThreadBuffers::prepare(const NeighbourList& nl, std::size_t n, bool with_torque) {
  split(nl, n, with_torque);
#pragma omp parallel for num_threads(threads_) schedule(static, 1)
  for (int t = 0; t < threads_; ++t) zero(t);
}

void ThreadBuffers::reduce_into(Particles& p, bool with_torque) {
  const std::size_t n = p.size();
#pragma omp for schedule(static)
  for (std::size_t i = 0; i < n; ++i) {
    p.force[i] = force_sum(i);
    if (with_torque) p.torque[i] = torque_sum(i);
  }
}

}  // namespace jamlab
