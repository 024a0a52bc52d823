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
#include <deque>
#include <functional>

#include "core/job.hpp"

namespace jamlab {

class RelaxationMonitor {
 public:
  enum class Verdict { kContinue, kJammed, kUnjammed, kCreep, kExhausted };

  RelaxationMonitor(const RelaxSpec& spec, long long particles);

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
  std::deque<double> samples_;
  std::size_t hypostatic_samples_ = 0;  // consecutive samples that failed Maxwell's count
};

}  // namespace jamlab
