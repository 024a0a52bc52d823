#include "core/relaxation_monitor.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace jamlab {

RelaxationMonitor::RelaxationMonitor(const RelaxSpec& spec, long long particles)
    : spec_(spec),
      kinetic_floor_total_(spec.kinetic_floor * static_cast<double>(particles)),
      sample_every_(std::max<long long>(1, spec.window / 20)),
      samples_per_window_(static_cast<std::size_t>(spec.window / sample_every_) + 1) {}

double RelaxationMonitor::spread() const {
  if (samples_.size() < samples_per_window_) return std::numeric_limits<double>::infinity();
  const auto [lo, hi] = std::minmax_element(samples_.begin(), samples_.end());
  double mean = 0;
  for (double s : samples_) mean += s;
  mean /= static_cast<double>(samples_.size());
  return mean > 0 ? (*hi - *lo) / mean : std::numeric_limits<double>::infinity();
}

RelaxationMonitor::Verdict RelaxationMonitor::observe(double pressure, double kinetic_energy,
                                                      const std::function<bool()>& hypostatic) {
  ++steps_;
  if (pressure < spec_.pressure_floor && kinetic_energy < kinetic_floor_total_)
    return Verdict::kUnjammed;
  if (steps_ % sample_every_ == 0) {
    samples_.push_back(pressure);
    if (samples_.size() > samples_per_window_) samples_.pop_front();
    if (pressure > spec_.pressure_floor && spread() <= spec_.tolerance) return Verdict::kJammed;
    // Not during the first window: a network still settling after the compression can fail
    // the count while it finds its contacts (docs/performance.md: a frictionless Hertz probe at
    // N = 512 that jams after 754,018 steps was stopped at 21,018 when this window counted).
    if ((spec_.stop_on_creep || spec_.stop_when_certain) && hypostatic && steps_ > spec_.window) {
      const bool failed = hypostatic();
      hypostatic_samples_ = failed ? hypostatic_samples_ + 1 : 0;
      rigid_samples_ = failed ? 0 : rigid_samples_ + 1;
      if (spec_.stop_when_certain) {
        if (rigid_samples_ >= samples_per_window_ && pressure > spec_.pressure_floor &&
            spread() <= spec_.certain_tolerance)
          return Verdict::kCertainJammed;
        if (hypostatic_samples_ >= samples_per_window_ && decays_to_floor())
          return Verdict::kCertainUnjammed;
      }
      // Falling by more than the tolerance also keeps this apart from a pressure that held
      // still, which the jammed test above has seen first.
      if (spec_.stop_on_creep && hypostatic_samples_ >= samples_per_window_ &&
          samples_.back() < samples_.front() * (1 - spec_.tolerance))
        return Verdict::kCreep;
    }
  }
  if (steps_ >= spec_.max_steps) return Verdict::kExhausted;
  return Verdict::kContinue;
}

bool RelaxationMonitor::decays_to_floor() const {
  if (samples_.size() < samples_per_window_ || !(spec_.pressure_floor > 0)) return false;
  // Least squares of ln P against the sample index.
  const double n = static_cast<double>(samples_.size());
  double sx = 0, sy = 0, sxx = 0, sxy = 0, syy = 0;
  for (std::size_t k = 0; k < samples_.size(); ++k) {
    if (!(samples_[k] > 0)) return false;
    const double x = static_cast<double>(k), y = std::log(samples_[k]);
    sx += x, sy += y, sxx += x * x, sxy += x * y, syy += y * y;
  }
  const double vx = sxx - sx * sx / n, vy = syy - sy * sy / n, cxy = sxy - sx * sy / n;
  if (!(vx > 0) || !(vy > 0)) return false;
  const double slope = cxy / vx;  // per sample
  if (!(slope < 0) || cxy * cxy / (vx * vy) < kDecayFit) return false;
  const double samples_to_floor =
      (std::log(spec_.pressure_floor) - std::log(samples_.back())) / slope;
  return static_cast<double>(steps_) + samples_to_floor * static_cast<double>(sample_every_) <=
         static_cast<double>(spec_.max_steps);
}

}  // namespace jamlab
