#pragma once
// Participation number Gamma = (M sum_i q_i^2)^-1, q_i = f_i / sum_j f_j, f_i = |fn + ft| of
// contact i (paper, eq. gamma): 1 for equal forces, 1/M when one contact carries everything.
#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>

#include "measure/packing.hpp"

namespace jamlab::measure {

struct ParticipationResult {
  std::int64_t contacts = 0;    // M
  std::optional<double> gamma;  // dimensionless; unset when M = 0 or every force is zero
};

ParticipationResult measure_participation(const Packing& packing);

// {"contacts", "gamma"}
nlohmann::json to_json(const ParticipationResult& result);

}  // namespace jamlab::measure
