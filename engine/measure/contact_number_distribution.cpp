#include "measure/contact_number_distribution.hpp"

#include <algorithm>
#include <cmath>

#include "measure/coordination.hpp"

namespace jamlab::measure {

ContactNumberDistribution measure_contact_numbers(const Packing& packing) {
  ContactNumberDistribution d;
  const std::vector<int> z = contact_counts(packing);
  d.particles = static_cast<std::int64_t>(z.size());
  const int z_max = z.empty() ? 0 : *std::max_element(z.begin(), z.end());
  d.counts.assign(static_cast<std::size_t>(z_max) + 1, 0);
  for (int c : z) ++d.counts[c];
  for (int k = 0; k <= z_max + 1; ++k) d.edges.push_back(k - 0.5);
  for (std::int64_t c : d.counts) {
    d.values.push_back(d.particles > 0 ? static_cast<double>(c) / d.particles : 0.0);
  }

  std::int64_t n = 0;
  double sum = 0;
  for (int c : z) {
    if (c > 0) {
      ++n;
      sum += c;
    }
  }
  if (n >= 2) {
    GaussianFit fit;
    fit.samples = n;
    fit.mean = sum / n;
    double squares = 0;
    for (int c : z) {
      if (c > 0) squares += (c - fit.mean) * (c - fit.mean);
    }
    fit.sd = std::sqrt(squares / static_cast<double>(n - 1));
    fit.mean_error = fit.sd / std::sqrt(static_cast<double>(n));
    fit.sd_error = fit.sd / std::sqrt(2.0 * static_cast<double>(n - 1));
    d.fit = fit;
  }
  return d;
}

nlohmann::json to_json(const ContactNumberDistribution& d) {
  std::vector<int> z(d.counts.size());
  for (std::size_t k = 0; k < z.size(); ++k) z[k] = static_cast<int>(k);
  nlohmann::json fit = nullptr;
  if (d.fit) {
    fit = {{"method", "moments"}, {"mean", d.fit->mean},         {"mean_error", d.fit->mean_error},
           {"sd", d.fit->sd},     {"sd_error", d.fit->sd_error}, {"samples", d.fit->samples}};
  }
  return {{"z", z},
          {"edges", d.edges},
          {"values", d.values},
          {"counts", d.counts},
          {"particles", d.particles},
          {"fit", fit}};
}

}  // namespace jamlab::measure
