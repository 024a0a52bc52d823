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
  clock_ += step_weight_;
  if (pressure < spec_.pressure_floor && kinetic_energy < kinetic_floor_total_)
    return Verdict::kUnjammed;
  if (sample_due()) {
    samples_.push_back(pressure);
    if (samples_.size() > samples_per_window_) samples_.pop_front();
    if (pressure > spec_.pressure_floor && spread() <= spec_.tolerance) return Verdict::kJammed;
    // Not during the first window: a network still settling after the compression can fail
    // the count while it finds its contacts (docs/performance.md: a frictionless Hertz probe at
    // N = 512 that jams after 754,018 steps was stopped at 21,018 when this window counted).
    if ((spec_.stop_on_creep || spec_.stop_when_certain) && hypostatic &&
        clock_ > static_cast<double>(spec_.window)) {
      const bool failed = hypostatic();
      hypostatic_samples_ = failed ? hypostatic_samples_ + 1 : 0;
      rigid_samples_ = failed ? 0 : rigid_samples_ + 1;
      if (spec_.stop_when_certain) {
        if (rigid_samples_ >= samples_per_window_ && pressure > spec_.pressure_floor &&
            spread() <= spec_.certain_tolerance)
          return Verdict::kCertainJammed;
        if (hypostatic_samples_ >= samples_per_window_ && decays_to_floor())
          return Verdict::kCertainUnjammed;
        if (falls_to_floor_soon()) return Verdict::kCertainFall;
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

bool RelaxationMonitor::sample_due() {
  // With weight 1 the clock counts the steps exactly, so this is steps % sample_every == 0.
  const auto due =
      static_cast<long long>(std::floor(clock_ / static_cast<double>(sample_every_) + 1e-9));
  if (due <= samples_taken_) return false;
  samples_taken_ = due;
  return true;
}

RelaxationMonitor::LogFit RelaxationMonitor::log_fit(std::size_t from, std::size_t to) const {
  // Least squares of ln P against the sample index.
  const double n = static_cast<double>(to - from);
  double sx = 0, sy = 0, sxx = 0, sxy = 0, syy = 0;
  for (std::size_t k = from; k < to; ++k) {
    if (!(samples_[k] > 0)) return {};
    const double x = static_cast<double>(k - from), y = std::log(samples_[k]);
    sx += x, sy += y, sxx += x * x, sxy += x * y, syy += y * y;
  }
  const double vx = sxx - sx * sx / n, vy = syy - sy * sy / n, cxy = sxy - sx * sy / n;
  if (!(vx > 0) || !(vy > 0)) return {};
  return {.valid = true, .slope = cxy / vx, .r2 = cxy * cxy / (vx * vy)};
}

bool RelaxationMonitor::decays_to_floor() const {
  if (samples_.size() < samples_per_window_ || !(spec_.pressure_floor > 0)) return false;
  const LogFit fit = log_fit(0, samples_.size());
  const double slope = fit.slope;  // per sample
  if (!fit.valid || !(slope < 0) || fit.r2 < kDecayFit) return false;
  const double samples_to_floor =
      (std::log(spec_.pressure_floor) - std::log(samples_.back())) / slope;
  return static_cast<double>(steps_) +
             real_steps(samples_to_floor * static_cast<double>(sample_every_)) <=
         static_cast<double>(spec_.max_steps);
}

bool RelaxationMonitor::falls_to_floor_soon() const {
  if (spec_.certain_horizon <= 0 || spec_.method != contract::RelaxMethod::damped_md ||
      samples_.size() < samples_per_window_ || !(spec_.pressure_floor > 0))
    return false;
  const LogFit whole = log_fit(0, samples_.size());
  if (!whole.valid || !(whole.slope < 0) || whole.r2 < kDecayFit) return false;
  // The rate in each half of the window (they share the middle sample).
  const std::size_t half = (samples_.size() - 1) / 2;
  const LogFit first = log_fit(0, half + 1), second = log_fit(half, 2 * half + 1);
  if (!first.valid || !second.valid || !(first.slope < 0) || !(second.slope < 0)) return false;
  // ln P falls by `drop` over the next half window at the second half's rate, and by `ratio`
  // times the previous half's fall in each half after that: a rate slowing geometrically,
  // which is faster than a creeping packing's rate slows and slower than a settling one's.
  const double need = std::log(samples_.back() / spec_.pressure_floor);
  if (!(need > 0)) return false;
  const double drop = -second.slope * static_cast<double>(half);
  const double ratio = second.slope / first.slope;
  double halves;  // half windows until the floor
  if (ratio >= 1) {
    halves = need / drop;
  } else {
    const double reachable = drop * ratio / (1 - ratio);
    if (!(reachable > need)) return false;
    // log1p: the ratio of a steady fall is 1 to within rounding.
    halves = std::log1p(-need * (1 - ratio) / (drop * ratio)) / std::log1p(-(1 - ratio));
  }
  const double steps_to_floor =
      halves * static_cast<double>(half) * static_cast<double>(sample_every_);
  return steps_to_floor <=
             static_cast<double>(spec_.certain_horizon) * static_cast<double>(spec_.window) &&
         static_cast<double>(steps_) + real_steps(steps_to_floor) <=
             static_cast<double>(spec_.max_steps);
}

}  // namespace jamlab
