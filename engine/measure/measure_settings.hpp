#pragma once
// The job's `measure` block: how the end-of-run measurements are binned. Every field has a
// default, so an absent or empty block is valid. Documented in docs/measurements.md.
#include <nlohmann/json.hpp>
#include <optional>

namespace jamlab::measure {

// Force magnitudes are binned after division by their mean (dimensionless).
struct ForceHistogramSettings {
  int linear_bins = 50;
  std::optional<double> linear_max;  // upper edge; unset: the largest sample (lower edge 0)
  int log_bins = 40;
  std::optional<double> log_min;  // unset: the smallest positive sample
  std::optional<double> log_max;  // unset: the largest sample
};

struct MeasureSettings {
  ForceHistogramSettings forces;
  int plasticity_bins = 50;          // bins on Sigma in [0, 1]
  double sliding_tolerance = 1e-6;   // a contact slides when Sigma >= 1 - tolerance
  double rdf_rmax = 5.0;             // g(r) range [mean diameters], clipped to L / 2
  double rdf_dr = 0.01;              // g(r) bin width [mean diameters]
  bool rattler_removal = true;       // also report Z with rattlers removed
  bool per_particle_stress = false;  // list every particle's pressure in the result
};

// `block` is the JSON object (or null for all defaults). Unknown keys, wrong types and
// out-of-range values throw jamlab::InputError naming "measure.<path>" and the value.
MeasureSettings parse_measure_settings(const nlohmann::json& block);

// The same layout parse_measure_settings reads; unset optionals are null.
nlohmann::json to_json(const MeasureSettings& settings);

}  // namespace jamlab::measure
