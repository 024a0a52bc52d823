#include "measure/histogram.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace jamlab::measure {

Histogram histogram_with_edges(const std::vector<double>& samples, std::vector<double> edges) {
  if (edges.size() < 2) throw std::invalid_argument("histogram: needs at least two edges");
  for (std::size_t k = 1; k < edges.size(); ++k) {
    if (!(edges[k] > edges[k - 1])) throw std::invalid_argument("histogram: edges must increase");
  }
  Histogram h;
  const std::size_t bins = edges.size() - 1;
  h.counts.assign(bins, 0);
  for (double x : samples) {
    ++h.total;
    // Comparing against the stored edges (not recomputing (x - lo) / width) keeps every
    // sample in the bin its printed edges say, with no rounding ambiguity.
    if (x < edges.front()) {
      ++h.below;
    } else if (x > edges.back() || std::isnan(x)) {
      ++h.above;
    } else {
      auto it = std::upper_bound(edges.begin(), edges.end(), x);
      std::size_t k = static_cast<std::size_t>(it - edges.begin()) - 1;
      ++h.counts[std::min(k, bins - 1)];
    }
  }
  h.values.assign(bins, 0.0);
  if (h.total > 0) {
    for (std::size_t k = 0; k < bins; ++k) {
      h.values[k] = static_cast<double>(h.counts[k]) /
                    (static_cast<double>(h.total) * (edges[k + 1] - edges[k]));
    }
  }
  h.edges = std::move(edges);
  return h;
}

Histogram linear_histogram(const std::vector<double>& samples, double lo, double hi, int bins) {
  if (bins < 1 || !(hi > lo)) throw std::invalid_argument("linear_histogram: bad range or bins");
  std::vector<double> edges(static_cast<std::size_t>(bins) + 1);
  for (int k = 0; k <= bins; ++k) edges[k] = lo + (hi - lo) * k / bins;
  edges.back() = hi;
  return histogram_with_edges(samples, std::move(edges));
}

Histogram log_histogram(const std::vector<double>& samples, double lo, double hi, int bins) {
  if (bins < 1 || !(lo > 0) || !(hi > lo)) {
    throw std::invalid_argument("log_histogram: bad range or bins");
  }
  std::vector<double> edges(static_cast<std::size_t>(bins) + 1);
  const double log_lo = std::log(lo);
  const double log_hi = std::log(hi);
  for (int k = 0; k <= bins; ++k) edges[k] = std::exp(log_lo + (log_hi - log_lo) * k / bins);
  edges.front() = lo;
  edges.back() = hi;
  return histogram_with_edges(samples, std::move(edges));
}

nlohmann::json to_json(const Histogram& h) {
  return {{"edges", h.edges}, {"values", h.values}, {"counts", h.counts},
          {"below", h.below}, {"above", h.above},   {"total", h.total}};
}

}  // namespace jamlab::measure
