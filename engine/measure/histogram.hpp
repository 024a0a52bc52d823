#pragma once
// Binned densities stored the way users plot them: edges and values, plus the raw counts so
// that histograms from several packings can be merged exactly.
#include <cstdint>
#include <nlohmann/json.hpp>
#include <vector>

namespace jamlab::measure {

struct Histogram {
  std::vector<double> edges;         // bins + 1 increasing edges, in the unit of the samples
  std::vector<double> values;        // density counts / (total * width) [1 / sample unit]
  std::vector<std::int64_t> counts;  // samples in [edges[k], edges[k+1]) (last bin closed)
  std::int64_t below = 0;            // samples < edges.front()
  std::int64_t above = 0;            // samples > edges.back()
  std::int64_t total = 0;            // all samples, in range or not
};

// The density is normalised by all samples, so it integrates to 1 - (below + above) / total:
// exactly 1 when the range covers every sample.
Histogram linear_histogram(const std::vector<double>& samples, double lo, double hi, int bins);
// Edges lo * (hi / lo)^(k / bins); needs 0 < lo < hi.
Histogram log_histogram(const std::vector<double>& samples, double lo, double hi, int bins);
// Counts samples into the given edges (at least two, increasing).
Histogram histogram_with_edges(const std::vector<double>& samples, std::vector<double> edges);

// {"edges", "values", "counts", "below", "above", "total"}
nlohmann::json to_json(const Histogram& histogram);

}  // namespace jamlab::measure
