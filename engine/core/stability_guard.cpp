#include "core/stability_guard.hpp"

#include <cmath>
#include <sstream>

#include "contract/worker_errors.hpp"

namespace jamlab {

void StabilityGuard::check(const StepReport& r, long long step) const {
  const double p = r.tally.virial_trace;
  std::ostringstream msg;
  msg.precision(4);
  const char* advice = "; reduce protocol.dt_fraction (or protocol.dt) or the compression rate";
  if (!std::isfinite(r.kinetic) || !std::isfinite(r.rotational) || !std::isfinite(p)) {
    msg << "non-finite kinetic energy or stress at step " << step << " (" << law_ << ")" << advice;
    throw UnstableError(step, contract::UnstableCause::non_finite, msg.str());
  }
  if (r.tally.max_overlap_ratio > max_ratio_) {
    msg << "overlap xi/R = " << r.tally.max_overlap_ratio << " at step " << step
        << " exceeds protocol.max_overlap_ratio = " << max_ratio_ << ", outside the validity of "
        << law_
        << "; if the compression itself drives the overlap (the same phi at any time step), "
           "lower protocol.rate or raise protocol.max_overlap_ratio, else reduce "
           "protocol.dt_fraction (or protocol.dt)";
    throw UnstableError(step, contract::UnstableCause::overlap, msg.str());
  }
  const double travel = std::sqrt(r.max_speed2) * dt_ / min_radius_;
  if (travel > 0.1) {
    msg << "a particle moved " << travel << " radii in one step at step " << step
        << " (kinetic energy runaway, " << law_ << ")" << advice;
    throw UnstableError(step, contract::UnstableCause::runaway, msg.str());
  }
}

void StabilityGuard::check_time_step(double omega_max, long long step) const {
  const double w = omega_max * dt_;
  if (!(w < 2)) {
    std::ostringstream msg;
    msg.precision(4);
    msg << "time step too large for the stiffest contacts at step " << step
        << ": omega_max dt = " << w << " exceeds the velocity Verlet limit 2 (" << law_
        << "); reduce protocol.dt_fraction (or protocol.dt) by at least " << w / 2 << "x";
    throw UnstableError(step, contract::UnstableCause::time_step, msg.str());
  }
}

}  // namespace jamlab
