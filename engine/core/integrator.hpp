#pragma once
// Velocity Verlet for translation and rotation with global viscous damping, kept apart from
// the force computation (HOOMD style). Damping forces -b m v use the half-step velocity, as
// LAMMPS fix viscous does, and enter both half kicks of the step.
#include <algorithm>
#include <cmath>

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
  VelocityVerlet(const Law& law, double dt, double damping, double rotational_damping)
      : law_(law), dt_(dt), b_(damping), b_rot_(rotational_damping) {}

  double dt() const { return dt_; }
  const Law& law() const { return law_; }

  // Forces of the current positions; builds the neighbour list when it is stale.
  ForceTally evaluate(System& sys) {
    refresh_list(sys);
    ForceTally t = compute_contact_forces(sys.particles, sys.box, sys.list,
                                          Law::kTangential ? &sys.history : nullptr, law_, dt_);
    add_damping(sys.particles);
    sys.forces_valid = true;
    return t;
  }

  // Builds the neighbour list (restoring checkpointed springs) without touching forces.
  void prepare(System& sys) { refresh_list(sys); }

  // One step. new_edge > 0 shrinks the box affinely to that edge [m] after the drift.
  StepReport step(System& sys, double new_edge = 0) {
    Particles& p = sys.particles;
    const std::size_t n = p.size();
    const double h = 0.5 * dt_;
    for (std::size_t i = 0; i < n; ++i) {
      p.vel[i] += p.force[i] * (h * p.inv_mass[i]);
      p.pos[i] += p.vel[i] * dt_;
    }
    if constexpr (Law::kTangential)
      for (std::size_t i = 0; i < n; ++i) p.omega[i] += p.torque[i] * (h * p.inv_inertia[i]);
    if (new_edge > 0) {
      const double s = new_edge / sys.box.edge;
      for (Vec3& x : p.pos) x *= s;
      sys.box.edge = new_edge;
    }
    for (Vec3& x : p.pos) x = sys.box.wrap(x);
    StepReport r;
    r.rebuilt = refresh_list(sys);
    r.tally = compute_contact_forces(p, sys.box, sys.list,
                                     Law::kTangential ? &sys.history : nullptr, law_, dt_);
    add_damping(p);
    double ke = 0, vmax2 = 0;
    for (std::size_t i = 0; i < n; ++i) {
      p.vel[i] += p.force[i] * (h * p.inv_mass[i]);
      const double v2 = dot(p.vel[i], p.vel[i]);
      ke += p.mass[i] * v2;
      vmax2 = std::max(vmax2, v2);
    }
    r.kinetic = 0.5 * ke;
    r.max_speed2 = vmax2;
    if constexpr (Law::kTangential) {
      double kr = 0;
      for (std::size_t i = 0; i < n; ++i) {
        p.omega[i] += p.torque[i] * (h * p.inv_inertia[i]);
        kr += dot(p.omega[i], p.omega[i]) / p.inv_inertia[i];
      }
      r.rotational = 0.5 * kr;
    }
    ++sys.step;
    sys.time += dt_;
    return r;
  }

 private:
  bool refresh_list(System& sys) {
    if (!sys.list.needs_rebuild(sys.particles, sys.box)) return false;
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

  void add_damping(Particles& p) const {
    if (b_ > 0)
      for (std::size_t i = 0; i < p.size(); ++i) p.force[i] -= p.vel[i] * (b_ * p.mass[i]);
    if constexpr (Law::kTangential) {
      if (b_rot_ > 0)
        for (std::size_t i = 0; i < p.size(); ++i)
          p.torque[i] -= p.omega[i] * (b_rot_ / p.inv_inertia[i]);
    }
  }

  Law law_;
  double dt_, b_, b_rot_;
  NeighbourList old_list_;
};

}  // namespace jamlab
