#pragma once
// Plasticity index Sigma = |ft| / (mu |fn|) per contact (paper, eq. plasticity): 1 on the
// Coulomb cone (sliding), below 1 for elastic (Mindlin) contacts. Only meaningful for a
// finite friction coefficient mu > 0.
#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <vector>

#include "measure/histogram.hpp"
#include "measure/packing.hpp"

namespace jamlab::measure {

struct PlasticityResult {
  double mu = 0;                 // friction coefficient of the packing
  std::int64_t contacts = 0;     // contacts with |fn| > 0, the ones Sigma is defined for
  std::int64_t zero_normal = 0;  // contacts left out because |fn| = 0
  std::int64_t sliding = 0;      // contacts with Sigma >= 1 - tolerance
  double sliding_fraction = 0;   // sliding / contacts (0 when contacts = 0)
  std::int64_t above_one = 0;    // Sigma > 1 + tolerance: beyond the cone, an engine bug
  std::optional<double> mean;    // mean Sigma
  std::optional<double> max;     // largest Sigma
  Histogram histogram;           // on [0, 1]; values in (1, 1 + tolerance] go to the last bin
};

// Sigma per contact, NaN where |fn| = 0. Needs a frictional packing with finite mu.
std::vector<double> plasticity_indices(const Packing& packing);

// Unset for frictionless packings and for mu = infinity (Sigma would be 0 everywhere).
std::optional<PlasticityResult> measure_plasticity(const Packing& packing, int bins,
                                                   double tolerance);

// Field names as in the struct, "histogram" as a histogram object.
nlohmann::json to_json(const PlasticityResult& result);

}  // namespace jamlab::measure
