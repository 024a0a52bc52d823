#pragma once
// Whether a field of a Slurm format ("2-05:00:00", "4-7") is a plain non-negative integer.
#include <algorithm>
#include <cctype>
#include <string>

namespace jamlab::orch {

inline bool all_digits(const std::string& s) {
  return !s.empty() &&
         std::all_of(s.begin(), s.end(), [](unsigned char c) { return std::isdigit(c) != 0; });
}

}  // namespace jamlab::orch
