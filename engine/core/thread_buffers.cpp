#include "core/thread_buffers.hpp"

#include <omp.h>

#include <algorithm>

namespace jamlab {

void ThreadBuffers::prepare(const NeighbourList& nl, std::size_t n, bool with_torque) {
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
  if (with_torque) torque_.resize(threads_);
#pragma omp parallel for num_threads(threads_) schedule(static, 1)
  for (int t = 0; t < threads_; ++t) {
    force_[t].assign(n, Vec3{});
    if (with_torque) torque_[t].assign(n, Vec3{});
  }
}

void ThreadBuffers::reduce_into(Particles& p, bool with_torque) {
  const std::size_t n = p.size();
#pragma omp for schedule(static)
  for (std::size_t i = 0; i < n; ++i) {
    Vec3 f = force_[0][i];
    for (int t = 1; t < threads_; ++t) f += force_[t][i];
    p.force[i] = f;
    if (with_torque) {
      Vec3 q = torque_[0][i];
      for (int t = 1; t < threads_; ++t) q += torque_[t][i];
      p.torque[i] = q;
    }
  }
}

}  // namespace jamlab
