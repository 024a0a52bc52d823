#pragma once
// Distribution P(z) of the number of contacts per particle (paper, IV.B.2) and its Gaussian
// fit over the contact network (floaters, z = 0, excluded).
#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <vector>

#include "measure/packing.hpp"

namespace jamlab::measure {

// Gaussian fitted by moments over the particles with z >= 1 (the maximum-likelihood fit, with
// the unbiased n - 1 in the variance): sample mean and standard deviation, with asymptotic
// standard errors sd / sqrt(n) and sd / sqrt(2 (n - 1)). Moments rather than a least-squares
// fit to P(z): no bins to choose, and the errors follow from the sample size.
struct GaussianFit {
  double mean = 0;
  double mean_error = 0;
  double sd = 0;
  double sd_error = 0;
  std::int64_t samples = 0;  // particles with z >= 1
};

struct ContactNumberDistribution {
  std::vector<double> edges;         // z - 1/2 for z = 0 .. z_max, then z_max + 1/2
  std::vector<double> values;        // fraction of all particles (floaters included) with z
  std::vector<std::int64_t> counts;  // particles with z contacts
  std::int64_t particles = 0;        // N
  std::optional<GaussianFit> fit;    // unset with fewer than two particles in the network
};

ContactNumberDistribution measure_contact_numbers(const Packing& packing);

// {"z": [0..z_max], "edges", "values", "counts", "particles", "fit": {...}|null}
nlohmann::json to_json(const ContactNumberDistribution& distribution);

}  // namespace jamlab::measure
