#pragma once
// Stops a run the moment its numbers stop meaning anything: non-finite values, an overlap
// beyond the force law's validity, or a particle crossing a tenth of its radius in one step
// (the signature of a time step too large for the contact stiffness), or a time step beyond
// the velocity Verlet limit omega_max dt < 2 of the stiffest contacts.
#include <string>

#include "core/integrator.hpp"

namespace jamlab {

class StabilityGuard {
 public:
  StabilityGuard(double max_overlap_ratio, double min_radius, double dt, std::string law_name)
      : max_ratio_(max_overlap_ratio),
        min_radius_(min_radius),
        dt_(dt),
        law_(std::move(law_name)) {}

  // Throws UnstableError naming the cause and the step.
  void check(const StepReport& r, long long step) const;
  // omega_max from stiffest_mode_omega(): beyond 2 / dt the integration cannot be trusted,
  // even when frictional sliding keeps it from blowing up.
  void check_time_step(double omega_max, long long step) const;
  // The time step of the steps checked from now on [s] (relax.dt_fraction).
  void set_dt(double dt) { dt_ = dt; }

 private:
  double max_ratio_, min_radius_, dt_;
  std::string law_;
};

}  // namespace jamlab
