#pragma once
// The progress bar at the bottom of a terminal. Log lines go above it: clear(), log, draw().
#include <string>

namespace jamlab::orch {

class Progress {
 public:
  explicit Progress(bool enabled) : enabled_(enabled) {}
  bool enabled() const { return enabled_; }
  void update(int done, int total, int running, double eta_s);
  void clear();
  void draw();

 private:
  bool enabled_;
  bool shown_ = false;
  std::string line_;
};

std::string format_duration(double seconds);

}  // namespace jamlab::orch
