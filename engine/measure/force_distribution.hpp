#pragma once
// Distributions of contact force magnitudes normalised by their mean (paper, IV.B.1):
// linear bins for the plateau, logarithmic bins for the tail, and the fit of P(f).
#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <vector>

#include "measure/gamma_law_fit.hpp"
#include "measure/histogram.hpp"
#include "measure/measure_settings.hpp"
#include "measure/packing.hpp"

namespace jamlab::measure {

struct ForceDistribution {
  std::int64_t samples = 0;       // contacts
  std::int64_t zero_samples = 0;  // contacts with zero magnitude (outside the log bins)
  double mean = 0;                // mean magnitude [N]; the histograms are of |f| / mean
  Histogram linear;               // edges on f / mean, density [1]
  Histogram log;
  std::optional<GammaLawFit> fit;
};

// Unset when there are no samples or all are zero (the normalisation is undefined).
std::optional<ForceDistribution> force_distribution(const std::vector<double>& magnitudes,
                                                    const ForceHistogramSettings& settings);

struct ForceDistributions {
  std::optional<ForceDistribution> normal;      // |fn| per contact
  std::optional<ForceDistribution> tangential;  // |ft| per contact, frictional packings only
};

ForceDistributions measure_force_distributions(const Packing& packing,
                                               const ForceHistogramSettings& settings);

// {"samples", "zero_samples", "mean", "linear": histogram, "log": histogram, "fit": fit|null}
nlohmann::json to_json(const ForceDistribution& distribution);
// {"normal": ...|null, "tangential": ...|null}
nlohmann::json to_json(const ForceDistributions& distributions);

}  // namespace jamlab::measure
