#include "core/relaxation_monitor.hpp"

#include <algorithm>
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
    if (spec_.stop_on_creep && hypostatic && steps_ > spec_.window) {
      hypostatic_samples_ = hypostatic() ? hypostatic_samples_ + 1 : 0;
      // Falling by more than the tolerance also keeps this apart from a pressure that held
      // still, which the jammed test above has seen first.
      if (hypostatic_samples_ >= samples_per_window_ &&
          samples_.back() < samples_.front() * (1 - spec_.tolerance))
        return Verdict::kCreep;
    }
  }
  if (steps_ >= spec_.max_steps) return Verdict::kExhausted;
  return Verdict::kContinue;
}

}  // namespace jamlab
