#pragma once
// Decides when relaxation at constant volume is over (paper Sec. III.B: the pressure stays
// unchanged over a window of steps), and stops early once the answer is certain: a packing
// whose pressure and kinetic energy have both fallen under their floors is unjammed.
// With relax.stop_on_creep it also stops, as unjammed, a packing whose contact network failed
// Maxwell's count (measure/rigidity.hpp) at every sample of a whole window, after the first
// window of relaxation, while the pressure fell by more than the tolerance: a likely answer,
// not a certain one. Such a network has floppy modes and cannot hold a pressure, so it must
// lose it or gain contacts; it is the rule the worker already applies to a final packing whose
// pressure held still (run_job.cpp), applied a window after the network first fails instead
// of when the pressure stops moving.
// With relax.stop_when_certain, after the first window, it stops a probe once its answer is
// certain, for a bisection needs only the answer: jammed when the network has passed Maxwell's
// count at every sample of a whole window and the pressure's spread over that window is within
// relax.certain_tolerance; unjammed when the network has failed the count over a whole window
// and the window's pressures fall on an exponential (R^2 >= kDecayFit) that reaches the
// pressure floor before relax.max_steps. Either way the run without the rule would end with the
// same classification unless the network changes its rigidity after a whole window without
// doing so; docs/performance.md measures how often that happens.
// With relax.certain_horizon = h as well (damped MD only), it stops as unjammed, whatever the
// network, a pressure that falls on an exponential over the window whose rate, slowing from
// the window's first half to its second as it slowed there, still takes it to the floor within
// h windows. Frictional packings that creep to zero pressure pass Maxwell's count (Z about 4.3
// against 4 at mu = 0.3), so the hypostatic rule never sees them; a jammed packing settling
// onto its pressure slows its fall faster than that and is projected to stop above the floor,
// unless its plateau lies within the fall the horizon projects (relaxation_monitor_test.cpp).
// The projection is kept short because it is an extrapolation. Replayed on the thermo logs of
// 2,123 damped-MD relaxations (tools/bench/horizon-replay), it stopped none that converged
// jammed up to h = 15, but from h = 3 on some that relax.max_steps had ended while their
// pressure still fell, which the run without it calls jammed.
#include <cmath>
#include <deque>
#include <functional>

#include "core/job.hpp"

namespace jamlab {

class RelaxationMonitor {
 public:
  enum class Verdict {
    kContinue,
    kJammed,
    kUnjammed,
    kCreep,
    kExhausted,
    kCertainJammed,
    kCertainUnjammed,
    kCertainFall  // unjammed: the pressure is projected to reach the floor (certain_horizon)
  };
  static constexpr double kDecayFit = 0.98;

  RelaxationMonitor(const RelaxSpec& spec, long long particles);

  // From the next step on, each step spans `weight` steps of the step the relaxation started
  // with (relax.dt_after): the window, the samples and the projections are spans of time.
  // A ratio of two fractions of t_ref is an integer up to rounding; kept exact, the clock
  // meets the sample times on the step.
  void set_step_weight(double weight) {
    const double whole = std::round(weight);
    step_weight_ = std::abs(weight - whole) <= 1e-9 * whole ? whole : weight;
  }

  // Feed every relaxation step: pressure [Pa], translational kinetic energy [J]. `hypostatic`
  // (whether the contact network now fails Maxwell's count) is called at sample steps only,
  // and only with relax.stop_on_creep.
  Verdict observe(double pressure, double kinetic_energy,
                  const std::function<bool()>& hypostatic = {});

  long long steps() const { return steps_; }
  // Relative spread (max - min) / mean of the pressure over the last window (inf until full).
  double spread() const;
  bool window_filled() const { return samples_.size() >= samples_per_window_; }
  // The window's first and last pressure samples [Pa] (0 until the first sample).
  double window_first() const { return samples_.empty() ? 0 : samples_.front(); }
  double window_last() const { return samples_.empty() ? 0 : samples_.back(); }

 private:
  RelaxSpec spec_;
  double kinetic_floor_total_;
  long long sample_every_;
  std::size_t samples_per_window_;
  long long steps_ = 0;
  // Time since the start in steps of the first step size, and the weight of a step in it.
  double clock_ = 0, step_weight_ = 1;
  long long samples_taken_ = 0;
  bool sample_due();
  // Steps of the current size that span `clock` steps of the first.
  double real_steps(double clock) const { return clock / step_weight_; }
  std::deque<double> samples_;
  std::size_t hypostatic_samples_ = 0;  // consecutive samples that failed Maxwell's count
  std::size_t rigid_samples_ = 0;       // consecutive samples that passed it
  // The window's pressures on an exponential that reaches the floor before max_steps.
  bool decays_to_floor() const;
  // The window's pressures falling at a slowing rate that reaches the floor within
  // relax.certain_horizon windows.
  bool falls_to_floor_soon() const;
  struct LogFit {
    bool valid = false;
    double slope = 0;  // of ln P per sample
    double r2 = 0;
  };
  // Least squares of ln P on samples_[from, to) against their index.
  LogFit log_fit(std::size_t from, std::size_t to) const;
};

}  // namespace jamlab
