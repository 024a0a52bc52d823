#pragma once
// The contact force loop, a template on the force law: one instantiation per law, no branch
// or virtual call per pair.
//
// Pairs are handled in batches (contact_batch.hpp) in three passes, because one pair at a
// time was latency-bound: each contact is a chain sqrt -> divide -> sqrt -> Coulomb test, and
// the touching-or-not branch cannot be predicted (in a dense packing a quarter of the list's
// pairs do not touch, in no pattern), and that loop is where a step spends its time.
//   1. gather: every list pair's separation; the touching ones are appended to the batch
//      without a branch (the others' springs are cleared once the batch's arithmetic has read
//      its own);
//   2. arithmetic: the batch's contacts across SIMD lanes, padded to whole vectors, and no
//      contact's bits depend on where in a batch it fell (contact_batch_test.cpp checks every
//      slot: the main vector loop and its remainder must round alike);
//   3. scatter: forces, torques and springs back to the particles, in list order.
// The arithmetic is that of reference_contact_forces() (pair_kernel_reference.hpp), the
// oracle it is tested against; only the order of the sums differs.
#include <omp.h>

#include <algorithm>
#include <vector>

#include "core/contact_batch.hpp"
#include "core/force_tally.hpp"
#include "core/neighbour_list.hpp"
#include "core/particles.hpp"
#include "core/periodic_box.hpp"
#include "core/tangential_history.hpp"
#include "core/thread_buffers.hpp"

namespace jamlab {

// Clears the springs of list pairs [from, to).
inline void forget_springs(Vec3* spring, std::uint32_t from, std::uint32_t to) {
  std::fill(spring + from, spring + to, Vec3{});
}

// Contact forces of the pairs in rows [begin, end), added into `force` and `torque` (arrays
// of N, torque unused without tangential forces); updates those rows' springs with the
// relative motion over dt [s] (velocities are those at the half step, as in velocity Verlet).
// Force sums run in list order, which is canonical (neighbour_list.hpp), so the result does
// not depend on when the list was built.
// kGhosts: the sink's remapped neighbours and ghost copies stand for later threads' particles
// (thread_buffers.hpp); the arithmetic, and so the bits, are the same. Not with kPrefetch.
template <class Law, bool kPrefetch, bool kGhosts = false>
ForceTally accumulate_rows(const Particles& p, const PeriodicBox& box, const NeighbourList& nl,
                           TangentialHistory* history, const Law& law, double dt, std::size_t begin,
                           std::size_t end, Vec3* force, Vec3* torque, const SpillSink& sink) {
  ContactBatch<Law> batch;
  ForceTally tally;
  const std::uint32_t* row = nl.row_start.data();
  const std::uint32_t* nb = kGhosts ? sink.remap : nl.neighbour.data();
  Vec3* spring = Law::kTangential ? history->spring.data() : nullptr;
  const Vec3* pos = p.pos.data();
  const double* radius = p.radius.data();
  // A copy the stores below cannot alias: its edge and 1/edge stay in registers.
  const PeriodicBox cell = box;
  int n = 0;
  // A lost contact forgets its spring. Once a batch's arithmetic has read its springs, every
  // list pair gathered into it, from `settled` on, is cleared in one sweep and the scatter
  // stores the touching ones' new springs: cheaper than listing the pairs apart one by one in
  // the gather (docs/performance.md).
  std::uint32_t settled = row[begin];
  const std::uint32_t own_end = sink.own_end;
  constexpr std::uint32_t kAhead = 24;
  const std::uint32_t last_pair = row[end] > 0 ? row[end] - 1 : 0;
  for (std::size_t i = begin; i < end; ++i) {
    const Vec3 xi_pos = pos[i];
    const double ri = radius[i];
    for (std::uint32_t k = row[i]; k < row[i + 1]; ++k) {
      if constexpr (kPrefetch) {
        const std::uint32_t ahead = nb[std::min(k + kAhead, last_pair)];
        __builtin_prefetch(&pos[ahead]);
        __builtin_prefetch(&radius[ahead]);
        if (ahead < own_end) __builtin_prefetch(&force[ahead], 1);
        if constexpr (Law::kTangential) {  // for the relative velocity at the contact
          __builtin_prefetch(&p.vel[ahead]);
          __builtin_prefetch(&p.omega[ahead]);
          if (ahead < own_end) __builtin_prefetch(&torque[ahead], 1);
          // The arithmetic reads a batch's springs by gathers, all at once, which stall on a
          // large system unless the lines are on their way (docs/performance.md).
          __builtin_prefetch(&spring[std::min(k + 64, last_pair)], 1);
        }
      }
      const std::uint32_t j = nb[k];
      Vec3 xj;
      double rj;
      if constexpr (kGhosts) {
        const bool ghost = is_ghost(j);
        const std::uint32_t at = unmarked(j);
        xj = (ghost ? sink.ghost_pos : pos)[at];
        rj = (ghost ? sink.ghost_radius : radius)[at];
      } else {
        xj = pos[j], rj = radius[j];
      }
      const Vec3 d = cell.minimum_image(xi_pos - xj);
      const double touch = ri + rj;
      const bool touching = squared_norm(d.x, d.y, d.z) < touch * touch;
      batch.put(n, static_cast<std::uint32_t>(i), j, k, d, ri, rj);
      n += touching;
      if (n == batch.kCapacity) {
        batch.template evaluate<kGhosts>(n, law, p, spring, dt, tally, sink);
        if constexpr (Law::kTangential) forget_springs(spring, settled, k + 1), settled = k + 1;
        batch.template scatter<kGhosts>(n, force, torque, spring, sink);
        n = 0;
      }
    }
  }
  if (n > 0) batch.template evaluate<kGhosts>(n, law, p, spring, dt, tally, sink);
  if constexpr (Law::kTangential) forget_springs(spring, settled, row[end]);
  if (n > 0) batch.template scatter<kGhosts>(n, force, torque, spring, sink);
  return tally;
}

// Particles from which the gather fetches each pair's partner ahead (pair k + 24 while pair k
// is gathered: its position, radius, velocities, and its force and torque lines for the scatter's
// writes) and the spring of pair k + 64. The hardware cannot guess these indirect loads once the
// arrays are out of cache (1e6, interleaved: 6.6-7.0 M to 9.1-9.8 M particle-steps/s), while in
// cache the extra loads cost up to a quarter (1e3: 15.7 M to 11.9 M). docs/performance.md.
constexpr std::size_t kPrefetchFrom = 50000;

// accumulate_rows, with the prefetch from kPrefetchFrom particles on, and reading ghosts where
// the sink has them (thread_buffers.hpp).
template <class Law>
ForceTally accumulate_contact_forces(const Particles& p, const PeriodicBox& box,
                                     const NeighbourList& nl, TangentialHistory* history,
                                     const Law& law, double dt, std::size_t begin, std::size_t end,
                                     Vec3* force, Vec3* torque,
                                     const SpillSink& sink = SpillSink{}) {
  // Ghosts are kept only where the gather does not prefetch.
  static_assert(kGhostsBelow <= kPrefetchFrom);
  if (sink.remap)
    return accumulate_rows<Law, false, true>(p, box, nl, history, law, dt, begin, end, force,
                                             torque, sink);
  return p.size() >= kPrefetchFrom
             ? accumulate_rows<Law, true, false>(p, box, nl, history, law, dt, begin, end, force,
                                                 torque, sink)
             : accumulate_rows<Law, false, false>(p, box, nl, history, law, dt, begin, end, force,
                                                  torque, sink);
}

// Thread t's share, called by every thread of a parallel region: the ghosts of its particles
// for the threads before it, then, after a barrier, the contact forces of its rows, written in
// place on its particles, then, after another, the other threads' spills that land on them
// (thread_buffers.hpp). The split must be ready for this list.
template <class Law>
ForceTally thread_contact_forces(Particles& p, const PeriodicBox& box, const NeighbourList& nl,
                                 TangentialHistory* history, const Law& law, double dt,
                                 ThreadBuffers& buffers, int t) {
  buffers.zero(p, t, Law::kTangential);
  if (buffers.keeps_ghosts()) {
    buffers.write_ghosts(p, t, Law::kTangential);
#pragma omp barrier
  }
  const ForceTally tally = accumulate_contact_forces(
      p, box, nl, history, law, dt, buffers.begin(t), buffers.end(t), p.force.data(),
      Law::kTangential ? p.torque.data() : nullptr, buffers.sink(t));
#pragma omp barrier
  buffers.add_spills(p, t, Law::kTangential);
  return tally;
}

// Contact forces and torques on every particle for the current positions (see
// accumulate_contact_forces), split between threads as thread_buffers.hpp explains.
template <class Law>
ForceTally compute_contact_forces(Particles& p, const PeriodicBox& box, const NeighbourList& nl,
                                  TangentialHistory* history, const Law& law, double dt,
                                  ThreadBuffers* buffers = nullptr) {
  const std::size_t n = p.size();
  const int threads = buffers ? buffers->threads() : 1;
  if (threads <= 1) {
    std::fill(p.force.begin(), p.force.end(), Vec3{});
    if constexpr (Law::kTangential) std::fill(p.torque.begin(), p.torque.end(), Vec3{});
    return accumulate_contact_forces(p, box, nl, history, law, dt, 0, n, p.force.data(),
                                     Law::kTangential ? p.torque.data() : nullptr);
  }
  if (!buffers->split_for(nl, n)) buffers->split(nl, p);
  std::vector<ForceTally> partial(threads);
#pragma omp parallel num_threads(threads)
  {
    const int t = omp_get_thread_num();
    partial[t] = thread_contact_forces(p, box, nl, history, law, dt, *buffers, t);
  }
  ForceTally total;
  for (const ForceTally& pt : partial) total.add(pt);
  return total;
}

}  // namespace jamlab
