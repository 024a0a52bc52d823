#pragma once
// Radial distribution function g(r) over pair distances under the minimum image (paper,
// IV.B.2), normalised by the ideal-gas pair count so that g -> 1 at large r.
#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <vector>

#include "measure/packing.hpp"

namespace jamlab::measure {

struct RadialDistribution {
  double mean_diameter = 0;          // 2 <R> [m]; rmax and dr were given in this unit
  double dr = 0;                     // bin width [m]
  double rmax = 0;                   // bins * dr <= L / 2 [m]
  std::vector<double> edges;         // k dr [m]
  std::vector<double> values;        // g in each bin [1]
  std::vector<std::int64_t> counts;  // pairs (each once) with distance in the bin
  double r0 = 0;                     // centre of the highest bin, the first peak [m]
  double peak_height = 0;            // g there
  std::optional<double> g_sqrt3_r0;  // g in the bin holding sqrt(3) r0 (second-peak split)
  std::optional<double> g_2r0;       // g in the bin holding 2 r0
};

// `rmax_diameters` and `dr_diameters` in mean diameters; rmax is clipped to L / 2. A cell
// list of edge >= rmax keeps the cost O(N * pairs within rmax). Unset when N < 2 or all
// radii are zero (no length unit).
std::optional<RadialDistribution> measure_rdf(const Packing& packing, double rmax_diameters,
                                              double dr_diameters);

// Field names as in the struct.
nlohmann::json to_json(const RadialDistribution& rdf);

}  // namespace jamlab::measure
