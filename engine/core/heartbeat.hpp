#pragma once
// The worker's sign of life (docs/worker-contract.md, Progress): the file `heartbeat` in the
// output directory, rewritten atomically at most every `interval` seconds of wall time while
// the run advances, with the step count. It is written from the integration loop itself, not
// from a timer thread, so a worker stuck inside a step stops beating and the orchestrator can
// tell a hung worker from a slow one.
#include <chrono>
#include <string>

namespace jamlab {

class Heartbeat {
 public:
  // Writes the first beat at once (step `step`).
  Heartbeat(std::string out_dir, long long step, double interval_s = kDefaultIntervalS);
  // Cheap: looks at the clock every kCheckEvery calls, writes when the interval has passed;
  // `phi` (a callable, O(N)) is evaluated only for a beat that is written.
  template <class Phi>
  void beat(long long step, const Phi& phi) {
    if (++calls_ % kCheckEvery == 0 && due()) write(step, phi(), "run");
  }
  // Writes now, with a phase name ("measure", "write").
  void mark(long long step, double phi, const char* phase);

  static constexpr double kDefaultIntervalS = 2.0;
  static constexpr long long kCheckEvery = 16;

 private:
  bool due() const { return std::chrono::steady_clock::now() - last_ >= interval_; }
  void write(long long step, double phi, const char* phase);
  std::string path_;
  std::chrono::steady_clock::time_point last_;
  std::chrono::duration<double> interval_;
  long long calls_ = 0;
  long long beats_ = 0;
};

}  // namespace jamlab
