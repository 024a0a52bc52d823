#pragma once
// Decides when relaxation at constant volume is over (paper Sec. III.B: the pressure stays
// unchanged over a window of steps), and stops early once the answer is certain: a packing
// whose pressure and kinetic energy have both fallen under their floors is unjammed.
#include <deque>

#include "core/job.hpp"

namespace jamlab {

class RelaxationMonitor {
 public:
  enum class Verdict { kContinue, kJammed, kUnjammed, kExhausted };

  RelaxationMonitor(const RelaxSpec& spec, long long particles);

  // Feed every relaxation step: pressure [Pa], translational kinetic energy [J].
  Verdict observe(double pressure, double kinetic_energy);

  long long steps() const { return steps_; }
  // Relative spread (max - min) / mean of the pressure over the last window (inf until full).
  double spread() const;

 private:
  RelaxSpec spec_;
  double kinetic_floor_total_;
  long long sample_every_;
  std::size_t samples_per_window_;
  long long steps_ = 0;
  std::deque<double> samples_;
};

}  // namespace jamlab
