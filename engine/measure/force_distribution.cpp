#include "measure/force_distribution.hpp"

#include <algorithm>
#include <cmath>

#include "measure/vec_norm.hpp"

namespace jamlab::measure {

std::optional<ForceDistribution> force_distribution(const std::vector<double>& magnitudes,
                                                    const ForceHistogramSettings& settings) {
  if (magnitudes.empty()) return std::nullopt;
  double sum = 0;
  for (double f : magnitudes) sum += f;
  const double mean = sum / static_cast<double>(magnitudes.size());
  if (!(mean > 0) || !std::isfinite(mean)) return std::nullopt;

  ForceDistribution d;
  d.samples = static_cast<std::int64_t>(magnitudes.size());
  d.mean = mean;
  std::vector<double> f(magnitudes.size());
  double largest = 0;
  double smallest_positive = INFINITY;
  for (std::size_t k = 0; k < f.size(); ++k) {
    f[k] = magnitudes[k] / mean;
    largest = std::max(largest, f[k]);
    if (f[k] > 0) {
      smallest_positive = std::min(smallest_positive, f[k]);
    } else {
      ++d.zero_samples;
    }
  }
  d.linear = linear_histogram(f, 0.0, settings.linear_max.value_or(largest), settings.linear_bins);
  double lo = settings.log_min.value_or(smallest_positive);
  double hi = settings.log_max.value_or(largest);
  if (!(hi > lo)) {
    // An empty range: all positive samples equal, or one user bound on the wrong side of the
    // samples. Keep the user's bound and open a decade (half a decade each way when both are
    // automatic) so that the histogram still exists.
    if (settings.log_min) {
      hi = lo * 10;
    } else if (settings.log_max) {
      lo = hi / 10;
    } else {
      lo = hi / std::sqrt(10.0);
      hi = hi * std::sqrt(10.0);
    }
  }
  d.log = log_histogram(f, lo, hi, settings.log_bins);
  d.fit = fit_gamma_law(f);
  return d;
}

ForceDistributions measure_force_distributions(const Packing& packing,
                                               const ForceHistogramSettings& settings) {
  ForceDistributions r;
  std::vector<double> normal;
  std::vector<double> tangential;
  normal.reserve(packing.contacts.size());
  for (const Contact& c : packing.contacts) {
    normal.push_back(norm(c.fn));
    tangential.push_back(norm(c.ft));
  }
  r.normal = force_distribution(normal, settings);
  if (packing.frictional()) r.tangential = force_distribution(tangential, settings);
  return r;
}

nlohmann::json to_json(const ForceDistribution& d) {
  return {{"samples", d.samples},  {"zero_samples", d.zero_samples},
          {"mean", d.mean},        {"linear", to_json(d.linear)},
          {"log", to_json(d.log)}, {"fit", d.fit ? to_json(*d.fit) : nlohmann::json(nullptr)}};
}

nlohmann::json to_json(const ForceDistributions& d) {
  return {{"normal", d.normal ? to_json(*d.normal) : nlohmann::json(nullptr)},
          {"tangential", d.tangential ? to_json(*d.tangential) : nlohmann::json(nullptr)}};
}

}  // namespace jamlab::measure
