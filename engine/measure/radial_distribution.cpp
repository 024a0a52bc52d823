#include "measure/radial_distribution.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "measure/json_nullable.hpp"

namespace jamlab::measure {

namespace {

// Adds each pair closer than rmax to its bin; `visit` order does not matter (integer counts).
class PairCounter {
 public:
  PairCounter(const Packing& p, double dr, std::size_t bins)
      : packing_(p), box_(p.box), dr_(dr), rmax2_((dr * bins) * (dr * bins)), counts_(bins, 0) {}

  void pair(std::size_t i, std::size_t j) {
    double r2 = 0;
    for (int a = 0; a < 3; ++a) {
      double d = packing_.position[i][a] - packing_.position[j][a];
      d -= box_ * std::nearbyint(d / box_);
      r2 += d * d;
    }
    if (r2 >= rmax2_) return;
    const auto k = static_cast<std::size_t>(std::sqrt(r2) / dr_);
    ++counts_[std::min(k, counts_.size() - 1)];
  }

  std::vector<std::int64_t>& counts() { return counts_; }

 private:
  const Packing& packing_;
  double box_;
  double dr_;
  double rmax2_;
  std::vector<std::int64_t> counts_;
};

void count_all_pairs(const Packing& p, PairCounter& counter) {
  for (std::size_t i = 0; i < p.size(); ++i) {
    for (std::size_t j = i + 1; j < p.size(); ++j) counter.pair(i, j);
  }
}

// Cells of edge L / cells >= rmax: every pair within rmax lies in the same or adjacent
// cells, and with at least 3 cells a side the 27 neighbours are distinct, so j > i counts
// each pair exactly once.
void count_cell_pairs(const Packing& p, int cells, PairCounter& counter) {
  const std::size_t total = static_cast<std::size_t>(cells) * cells * cells;
  auto coordinate = [&](double x) {
    const double wrapped = x - p.box * std::floor(x / p.box);
    return std::clamp(static_cast<int>(wrapped / p.box * cells), 0, cells - 1);
  };
  std::vector<int> cell_of(p.size());
  std::vector<std::size_t> start(total + 1, 0);
  for (std::size_t i = 0; i < p.size(); ++i) {
    const auto& x = p.position[i];
    cell_of[i] = (coordinate(x[0]) * cells + coordinate(x[1])) * cells + coordinate(x[2]);
    ++start[cell_of[i] + 1];
  }
  for (std::size_t c = 0; c < total; ++c) start[c + 1] += start[c];
  std::vector<std::size_t> members(p.size());
  std::vector<std::size_t> fill(start.begin(), start.end() - 1);
  for (std::size_t i = 0; i < p.size(); ++i) members[fill[cell_of[i]]++] = i;

  auto wrap = [cells](int c) { return (c + cells) % cells; };
  for (int cx = 0; cx < cells; ++cx) {
    for (int cy = 0; cy < cells; ++cy) {
      for (int cz = 0; cz < cells; ++cz) {
        const std::size_t home = (static_cast<std::size_t>(cx) * cells + cy) * cells + cz;
        for (int dx = -1; dx <= 1; ++dx) {
          for (int dy = -1; dy <= 1; ++dy) {
            for (int dz = -1; dz <= 1; ++dz) {
              const std::size_t other =
                  (static_cast<std::size_t>(wrap(cx + dx)) * cells + wrap(cy + dy)) * cells +
                  wrap(cz + dz);
              for (std::size_t a = start[home]; a < start[home + 1]; ++a) {
                const std::size_t i = members[a];
                for (std::size_t b = start[other]; b < start[other + 1]; ++b) {
                  if (members[b] > i) counter.pair(i, members[b]);
                }
              }
            }
          }
        }
      }
    }
  }
}

std::optional<double> g_at(const RadialDistribution& rdf, double r) {
  if (r >= rdf.rmax) return std::nullopt;
  const auto k = static_cast<std::size_t>(r / rdf.dr);
  return rdf.values[std::min(k, rdf.values.size() - 1)];
}

}  // namespace

std::optional<RadialDistribution> measure_rdf(const Packing& packing, double rmax_diameters,
                                              double dr_diameters) {
  const std::size_t n = packing.size();
  if (n < 2) return std::nullopt;
  double sum_radius = 0;
  for (double r : packing.radius) sum_radius += r;
  RadialDistribution rdf;
  rdf.mean_diameter = 2 * sum_radius / static_cast<double>(n);
  if (!(rdf.mean_diameter > 0)) return std::nullopt;
  rdf.dr = dr_diameters * rdf.mean_diameter;
  const double reach = std::min(rmax_diameters * rdf.mean_diameter, packing.box / 2);
  const auto bins = std::max<std::size_t>(1, static_cast<std::size_t>(reach / rdf.dr));
  rdf.rmax = rdf.dr * static_cast<double>(bins);
  if (rdf.rmax > packing.box / 2) {
    // dr wider than L / 2: a single bin up to L / 2.
    rdf.dr = packing.box / 2;
    rdf.rmax = rdf.dr;
  }

  PairCounter counter(packing, rdf.dr, bins);
  // More cells than about 2 per particle only costs memory: cells wider than rmax stay valid.
  const int cells = std::min(static_cast<int>(packing.box / rdf.rmax),
                             std::max(3, static_cast<int>(std::cbrt(2.0 * n)) + 1));
  if (cells >= 3) {
    count_cell_pairs(packing, cells, counter);
  } else {
    count_all_pairs(packing, counter);
  }
  rdf.counts = std::move(counter.counts());

  // Ideal gas: N (N - 1) / 2 pairs spread uniformly over V; the shell lies inside the
  // minimum-image cube because rmax <= L / 2.
  const double volume = packing.box * packing.box * packing.box;
  const double pairs = 0.5 * static_cast<double>(n) * static_cast<double>(n - 1);
  rdf.edges.resize(bins + 1);
  rdf.values.resize(bins);
  for (std::size_t k = 0; k <= bins; ++k) rdf.edges[k] = rdf.dr * static_cast<double>(k);
  for (std::size_t k = 0; k < bins; ++k) {
    const double lo = rdf.edges[k];
    const double hi = rdf.edges[k + 1];
    const double shell = 4.0 / 3.0 * std::numbers::pi * (hi * hi * hi - lo * lo * lo);
    rdf.values[k] = static_cast<double>(rdf.counts[k]) / (pairs * shell / volume);
  }
  const auto peak = std::max_element(rdf.values.begin(), rdf.values.end()) - rdf.values.begin();
  rdf.r0 = 0.5 * (rdf.edges[peak] + rdf.edges[peak + 1]);
  rdf.peak_height = rdf.values[peak];
  rdf.g_sqrt3_r0 = g_at(rdf, std::sqrt(3.0) * rdf.r0);
  rdf.g_2r0 = g_at(rdf, 2 * rdf.r0);
  return rdf;
}

nlohmann::json to_json(const RadialDistribution& rdf) {
  return {{"mean_diameter", rdf.mean_diameter},
          {"dr", rdf.dr},
          {"rmax", rdf.rmax},
          {"edges", rdf.edges},
          {"values", rdf.values},
          {"counts", rdf.counts},
          {"r0", rdf.r0},
          {"peak_height", rdf.peak_height},
          {"g_sqrt3_r0", nullable(rdf.g_sqrt3_r0)},
          {"g_2r0", nullable(rdf.g_2r0)}};
}

}  // namespace jamlab::measure
