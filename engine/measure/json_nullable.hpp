#pragma once
// JSON has no NaN or infinity, and nlohmann would print them as null anyway; making "no
// value" an explicit null keeps results comparable with == (NaN != NaN).
#include <cmath>
#include <nlohmann/json.hpp>
#include <optional>

namespace jamlab::measure {

inline nlohmann::json nullable(const std::optional<double>& v) {
  return v && std::isfinite(*v) ? nlohmann::json(*v) : nlohmann::json(nullptr);
}

}  // namespace jamlab::measure
