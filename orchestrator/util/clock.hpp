#pragma once
#include <string>

namespace jamlab::orch {

// UTC wall-clock time as ISO 8601 with milliseconds, the format every timestamp column uses.
std::string now_iso();
// Seconds since the epoch, for durations and heartbeat ages.
double now_seconds();

// The time the scheduler and the executors decide by (timeouts, hang and stale limits,
// heartbeats, yield grace). Tests inject a clock they advance themselves, so that a timeout
// happens on an explicit step and never on how loaded the machine is.
class Clock {
 public:
  virtual ~Clock() = default;
  virtual double now() const = 0;  // seconds since the epoch
};
// now_seconds() as a Clock.
const Clock& system_clock();
// Parses now_iso()'s format back to epoch seconds (NaN when it does not parse).
double parse_iso(const std::string& s);
std::string host_name();

}  // namespace jamlab::orch
