#include "core/heartbeat.hpp"

#include <cstdio>
#include <cstdlib>
#include <filesystem>

namespace jamlab {

Heartbeat::Heartbeat(std::string out_dir, long long step, double interval_s)
    : path_(std::move(out_dir) + "/heartbeat"), interval_(interval_s) {
  // Tests shorten the interval to see beats from runs of a second.
  if (const char* env = std::getenv("JAMLAB_HEARTBEAT_S")) {
    char* end = nullptr;
    const double v = std::strtod(env, &end);
    if (end != env && v > 0 && v < 1e6) interval_ = std::chrono::duration<double>(v);
  }
  write(step, 0, "start");
}

void Heartbeat::mark(long long step, double phi, const char* phase) {
  write(step, phi, phase);
}

void Heartbeat::write(long long step, double phi, const char* phase) {
  last_ = std::chrono::steady_clock::now();
  ++beats_;
  // A beat that cannot be written (disk full) must not stop the run: the orchestrator then
  // sees no progress and, after its hang time, retries the job elsewhere or later.
  const std::string tmp = path_ + ".tmp";
  std::FILE* f = std::fopen(tmp.c_str(), "w");
  if (!f) return;
  const bool ok =
      std::fprintf(f, "beat %lld step %lld phi %.9g phase %s\n", beats_, step, phi, phase) > 0;
  if (std::fclose(f) != 0 || !ok) {
    std::remove(tmp.c_str());
    return;
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path_, ec);
}

}  // namespace jamlab
