#pragma once
// Velocity Verlet for translation and rotation with global viscous damping, kept apart from
// the force computation (HOOMD style). Damping forces -b m v use the half-step velocity, as
// LAMMPS fix viscous does, and enter both half kicks of the step.
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <type_traits>
#include <vector>

#include "core/pair_kernel.hpp"
#include "core/system.hpp"

namespace jamlab {

struct StepReport {
  ForceTally tally;
  double kinetic = 0;     // translational kinetic energy after the step [J]
  double rotational = 0;  // rotational kinetic energy [J]
  double max_speed2 = 0;  // largest |v|^2 [m^2/s^2]
  bool rebuilt = false;
};

template <class Law>
class VelocityVerlet {
 public:
  VelocityVerlet(const Law& law, double dt, double damping, double rotational_damping,
                 int threads = 1)
      : law_(law), dt_(dt), b_(damping), b_rot_(rotational_damping), buffers_(threads) {}

  int threads() const { return buffers_.threads(); }

  double dt() const { return dt_; }
  // For FIRE's adaptive step; frictionless laws only (springs integrate over dt).
  void set_dt(double dt) { dt_ = dt; }
  const Law& law() const { return law_; }

  // Forces of the current positions; builds the neighbour list when it is stale.
  ForceTally evaluate(System& sys) {
    refresh_list(sys);
    ForceTally t =
        compute_contact_forces(sys.particles, sys.box, sys.list,
                               Law::kTangential ? &sys.history : nullptr, law_, dt_, &buffers_);
    add_damping(sys.particles);
    sys.forces_valid = true;
    return t;
  }

  // Builds the neighbour list (restoring checkpointed springs) without touching forces.
  void prepare(System& sys) { refresh_list(sys); }

  // One step. new_edge > 0 shrinks the box affinely to that edge [m] after the drift.
  StepReport step(System& sys, double new_edge = 0) {
    return buffers_.threads() > 1 ? step_threaded(sys, new_edge) : step_serial(sys, new_edge);
  }

 private:
  struct ThreadPartial {
    ForceTally tally;
    double displacement2 = 0, kinetic = 0, rotational = 0, max_speed2 = 0;
    char pad[64];  // one cache line between threads' partials
  };

  // The whole step in one parallel region with three barriers: the fork and join of an
  // OpenMP region cost more than a barrier, and the serial O(N) passes between regions
  // (rebuild test, buffer split and zeroing) were what kept two threads far from 2x. The
  // arithmetic, its partition and its summation order are those of the serial passes, so a
  // given thread count gives the same bits as before.
  StepReport step_threaded(System& sys, double new_edge) {
    Particles& p = sys.particles;
    const std::size_t n = p.size();
    const int threads = buffers_.threads();
    const double h = 0.5 * dt_;
    const double s = new_edge > 0 ? new_edge / sys.box.edge : 1.0;
    if (new_edge > 0) sys.box.edge = new_edge;
    const PeriodicBox box = sys.box;
    const double budget2 = sys.list.displacement_budget2(p, box);
    partials_.assign(threads, ThreadPartial{});
    StepReport r;
    TangentialHistory* history = Law::kTangential ? &sys.history : nullptr;
    const bool split_ready = buffers_.split_for(sys.list, n);
#pragma omp parallel num_threads(threads)
    {
      const int t = omp_get_thread_num();
      // The drift takes the particles whose forces this thread computes, so that between
      // rebuilds no particle's lines move between cores twice a step.
      const std::size_t lo = split_ready ? buffers_.begin(t) : n * t / threads;
      const std::size_t hi = split_ready ? buffers_.end(t) : n * (t + 1) / threads;
      ThreadPartial& mine = partials_[t];
      mine.displacement2 = drift_range<true>(sys, lo, hi, h, new_edge > 0, s, box, budget2);
#pragma omp barrier
      // Every thread reaches the same verdict from the shared partials, so the serial block
      // and its barrier are paid only in the steps that rebuild the list (a few per hundred).
      bool due = budget2 < 0;
      for (const ThreadPartial& q : partials_) due = due || q.displacement2 > budget2;
      if (due || !buffers_.split_for(sys.list, n)) {
#pragma omp barrier
#pragma omp single
        {
          if (due) r.rebuilt = refresh_list(sys, true);
          if (!buffers_.split_for(sys.list, n)) buffers_.split(sys.list, p);
        }  // implicit barrier: the list and the split are ready
      }
      mine.tally = thread_contact_forces(p, box, sys.list, history, law_, dt_, buffers_, t);
      KickSums k;
      if (buffers_.keeps_ghosts()) {  // no other thread read these lines
        for (std::size_t i = buffers_.begin(t); i < buffers_.end(t); ++i) kick_second(p, i, h, k);
      } else {
        for (std::size_t i = buffers_.begin(t); i < buffers_.end(t); ++i) {
          claim_ahead(p.vel, i, buffers_.end(t));
          if constexpr (Law::kTangential) claim_ahead(p.omega, i, buffers_.end(t));
          kick_second(p, i, h, k);
        }
      }
      mine.kinetic = k.kinetic2, mine.rotational = k.rotational2, mine.max_speed2 = k.max_speed2;
    }
    for (const ThreadPartial& q : partials_) {
      r.tally.add(q.tally);
      r.kinetic += 0.5 * q.kinetic;
      r.rotational += 0.5 * q.rotational;
      r.max_speed2 = std::max(r.max_speed2, q.max_speed2);
    }
    ++sys.step;
    sys.time += dt_;
    return r;
  }

  // Asks for write ownership of a[i + 16] ahead of the store: where the split keeps no ghosts
  // the other thread read the lines of the particles next to the split in its pair loop, and
  // each store to such a line waits a round trip between the cores unless the claim is already
  // under way.
  static void claim_ahead(std::vector<Vec3>& a, std::size_t i, std::size_t end) {
    constexpr std::size_t kAhead = 16;
    if (i + kAhead < end) __builtin_prefetch(&a[i + kAhead], 1);
  }

  StepReport step_serial(System& sys, double new_edge) {
    Particles& p = sys.particles;
    const std::size_t n = p.size();
    const double h = 0.5 * dt_;
    const double s = new_edge > 0 ? new_edge / sys.box.edge : 1.0;
    if (new_edge > 0) sys.box.edge = new_edge;
    const PeriodicBox box = sys.box;
    const double budget2 = sys.list.displacement_budget2(p, box);
    const double worst2 = drift_range<false>(sys, 0, n, h, new_edge > 0, s, box, budget2);
    StepReport r;
    r.rebuilt = budget2 < 0 || worst2 > budget2 ? refresh_list(sys, true) : false;
    r.tally = compute_contact_forces(
        p, sys.box, sys.list, Law::kTangential ? &sys.history : nullptr, law_, dt_, &buffers_);
    KickSums k;
    for (std::size_t i = 0; i < n; ++i) kick_second(p, i, h, k);
    r.kinetic = 0.5 * k.kinetic2;
    r.rotational = 0.5 * k.rotational2;
    r.max_speed2 = k.max_speed2;
    ++sys.step;
    sys.time += dt_;
    return r;
  }

  // First half kick and drift of particles [lo, hi); returns their largest squared
  // displacement since the list's build (0 when budget2 < 0: a rebuild is due anyway). The
  // rebuild test is taken here, while each position is in registers, rather than in a pass of
  // its own; the arithmetic is NeighbourList::needs_rebuild's, so the verdicts are the same.
  // kClaim: ask for the lines ahead (claim_ahead), in the threaded step. Without ghosts another
  // thread read them in place; with ghosts no thread does, but the frictionless step with two
  // threads still ran 2 to 4 % faster with the claim (docs/performance.md, Two threads).
  template <bool kClaim>
  double drift_range(System& sys, std::size_t lo, std::size_t hi, double h, bool shrink, double s,
                     const PeriodicBox& box, double budget2) const {
    Particles& p = sys.particles;
    double worst2 = 0;
    // One loop for each case: a test inside the loop cost the frictionless step its gain.
    auto drift = [&](auto measured) {
      for (std::size_t i = lo; i < hi; ++i) {
        if constexpr (kClaim) claim_ahead(p.pos, i, hi);
        kick_drift(p, i, h, shrink, s, box);
        if constexpr (decltype(measured)::value)
          worst2 = std::max(worst2, sys.list.displacement2(i, p.pos[i], box));
      }
    };
    budget2 >= 0 ? drift(std::true_type{}) : drift(std::false_type{});
    return worst2;
  }

  // First half kick and drift of particle i, remapped affinely by s into a shrunk box.
  void kick_drift(Particles& p, std::size_t i, double h, bool shrink, double s,
                  const PeriodicBox& box) const {
    p.vel[i] += p.force[i] * (h * p.inv_mass[i]);
    Vec3 x = p.pos[i] + p.vel[i] * dt_;
    if (shrink) x *= s;
    p.pos[i] = box.wrap(x);
    if constexpr (Law::kTangential) p.omega[i] += p.torque[i] * (h * p.inv_inertia[i]);
  }

  struct KickSums {
    double kinetic2 = 0, rotational2 = 0, max_speed2 = 0;  // sum m v^2, sum I w^2, max v^2
  };
  // Damping and the second half kick of particle i, with its energies added to k.
  void kick_second(Particles& p, std::size_t i, double h, KickSums& k) const {
    damp(p, static_cast<std::ptrdiff_t>(i));
    p.vel[i] += p.force[i] * (h * p.inv_mass[i]);
    const double v2 = dot(p.vel[i], p.vel[i]);
    k.kinetic2 += p.mass[i] * v2;
    k.max_speed2 = std::max(k.max_speed2, v2);
    if constexpr (Law::kTangential) {
      p.omega[i] += p.torque[i] * (h * p.inv_inertia[i]);
      k.rotational2 += dot(p.omega[i], p.omega[i]) / p.inv_inertia[i];
    }
  }

  // Rebuilds the list (re-homing springs) when it is stale, or unconditionally when `due`.
  bool refresh_list(System& sys, bool due = false) {
    if (!due && !sys.list.needs_rebuild(sys.particles, sys.box)) return false;
    if constexpr (Law::kTangential) {
      if (sys.list.builds() == 0) {
        sys.list.build(sys.particles, sys.box);
        sys.history.restore(sys.list, sys.pending_springs);
        sys.pending_springs.clear();
      } else {
        old_list_ = sys.list;
        sys.list.build(sys.particles, sys.box);
        sys.history.rehome(old_list_, sys.list);
      }
    } else {
      sys.list.build(sys.particles, sys.box);
    }
    return true;
  }

  // Viscous drag -b m v (and -b_rot I omega) with the half-step velocity, added to the
  // contact force of particle i; it then enters both half kicks.
  void damp(Particles& p, std::ptrdiff_t i) const {
    if (b_ > 0) p.force[i] -= p.vel[i] * (b_ * p.mass[i]);
    if constexpr (Law::kTangential) {
      if (b_rot_ > 0) p.torque[i] -= p.omega[i] * (b_rot_ / p.inv_inertia[i]);
    }
  }
  void add_damping(Particles& p) const {
    for (std::size_t i = 0; i < p.size(); ++i) damp(p, static_cast<std::ptrdiff_t>(i));
  }

  Law law_;
  double dt_, b_, b_rot_;
  NeighbourList old_list_;
  ThreadBuffers buffers_;
  std::vector<ThreadPartial> partials_;
};

}  // namespace jamlab
