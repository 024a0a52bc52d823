#include "measure/plasticity.hpp"

#include <algorithm>
#include <cmath>

#include "measure/json_nullable.hpp"
#include "measure/vec_norm.hpp"

namespace jamlab::measure {

std::vector<double> plasticity_indices(const Packing& packing) {
  std::vector<double> sigma;
  sigma.reserve(packing.contacts.size());
  for (const Contact& c : packing.contacts) {
    const double fn = norm(c.fn);
    sigma.push_back(fn > 0 ? norm(c.ft) / (packing.friction * fn) : NAN);
  }
  return sigma;
}

std::optional<PlasticityResult> measure_plasticity(const Packing& packing, int bins,
                                                   double tolerance) {
  if (!packing.frictional() || !std::isfinite(packing.friction)) return std::nullopt;
  PlasticityResult r;
  r.mu = packing.friction;
  std::vector<double> binned;
  double sum = 0;
  for (double s : plasticity_indices(packing)) {
    if (std::isnan(s)) {
      ++r.zero_normal;
      continue;
    }
    ++r.contacts;
    sum += s;
    r.max = std::max(r.max.value_or(s), s);
    r.sliding += s >= 1 - tolerance;
    r.above_one += s > 1 + tolerance;
    // The engine's Coulomb cap leaves |ft| / (mu |fn|) a rounding error above 1; those
    // contacts are sliding and belong in the last bin, not outside the histogram.
    binned.push_back(s > 1 && s <= 1 + tolerance ? 1.0 : s);
  }
  if (r.contacts > 0) {
    r.sliding_fraction = static_cast<double>(r.sliding) / static_cast<double>(r.contacts);
    r.mean = sum / static_cast<double>(r.contacts);
  }
  r.histogram = linear_histogram(binned, 0.0, 1.0, bins);
  return r;
}

nlohmann::json to_json(const PlasticityResult& r) {
  return {{"mu", r.mu},
          {"contacts", r.contacts},
          {"zero_normal", r.zero_normal},
          {"sliding", r.sliding},
          {"sliding_fraction", r.sliding_fraction},
          {"above_one", r.above_one},
          {"mean", nullable(r.mean)},
          {"max", nullable(r.max)},
          {"histogram", to_json(r.histogram)}};
}

}  // namespace jamlab::measure
