#pragma once
#include <string>

namespace jamlab::orch {

// UTC wall-clock time as ISO 8601 with milliseconds, the format every timestamp column uses.
std::string now_iso();
// Seconds since the epoch, for durations and heartbeat ages.
double now_seconds();
// Parses now_iso()'s format back to epoch seconds (NaN when it does not parse).
double parse_iso(const std::string& s);
std::string host_name();

}  // namespace jamlab::orch
