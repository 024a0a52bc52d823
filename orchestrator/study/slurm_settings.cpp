#include "study/slurm_settings.hpp"

#include <fmt/format.h>

#include <sstream>
#include <stdexcept>
#include <vector>

#include "util/all_digits.hpp"

namespace jamlab::orch {
double parse_slurm_time_s(const std::string& text) {
  auto bad = [&](const char* why) {
    return std::invalid_argument(
        fmt::format("time limit '{}': {} (Slurm formats: minutes, M:S, "
                    "H:M:S, D-H, D-H:M, D-H:M:S)",
                    text, why));
  };
  std::string rest = text;
  double days = 0;
  auto dash = rest.find('-');
  if (dash != std::string::npos) {
    if (!all_digits(rest.substr(0, dash))) throw bad("days must be digits");
    days = std::stod(rest.substr(0, dash));
    rest = rest.substr(dash + 1);
  }
  std::vector<double> parts;
  std::stringstream ss(rest);
  std::string p;
  while (std::getline(ss, p, ':')) {
    if (!all_digits(p)) throw bad("expected digits");
    parts.push_back(std::stod(p));
  }
  if (parts.empty() || parts.size() > 3) throw bad("expected 1 to 3 fields");
  double s = 0;
  if (dash != std::string::npos) {
    // D-H, D-H:M, D-H:M:S
    s = parts[0] * 3600 + (parts.size() > 1 ? parts[1] * 60 : 0) +
        (parts.size() > 2 ? parts[2] : 0);
  } else if (parts.size() == 1) {
    s = parts[0] * 60;
  } else if (parts.size() == 2) {
    s = parts[0] * 60 + parts[1];
  } else {
    s = parts[0] * 3600 + parts[1] * 60 + parts[2];
  }
  s += days * 86400;
  if (s <= 0) throw bad("must be > 0");
  return s;
}

}  // namespace jamlab::orch
