#include "sched/progress.hpp"

#include <fmt/format.h>

#include <cmath>
#include <cstdio>

namespace jamlab::orch {

std::string format_duration(double s) {
  if (!std::isfinite(s) || s < 0) return "?";
  long t = std::lround(s);
  if (t >= 3600) return fmt::format("{}h{:02}m", t / 3600, (t % 3600) / 60);
  if (t >= 60) return fmt::format("{}m{:02}s", t / 60, t % 60);
  return fmt::format("{}s", t);
}

void Progress::update(int done, int total, int running, double eta_s) {
  if (!enabled_) return;
  int width = 30;
  int filled = total > 0 ? width * done / total : 0;
  line_ =
      fmt::format("[{}{}] {}/{} jobs, {} running, ETA {}", std::string(filled, '#'),
                  std::string(width - filled, '.'), done, total, running, format_duration(eta_s));
  draw();
}

void Progress::clear() {
  if (!enabled_ || !shown_) return;
  std::fputs("\r\033[K", stderr);
  shown_ = false;
}

void Progress::draw() {
  if (!enabled_ || line_.empty()) return;
  std::fputs(("\r\033[K" + line_).c_str(), stderr);
  std::fflush(stderr);
  shown_ = true;
}

}  // namespace jamlab::orch
