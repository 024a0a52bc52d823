#include "logic/fit_bootstrap.hpp"

#include <algorithm>
#include <cmath>
#include <random>
#include <set>

namespace jamlab::orch {
namespace {

Interval percentiles(std::vector<double> v) {
  if (v.empty()) return {NAN, NAN};
  std::sort(v.begin(), v.end());
  auto at = [&](double q) {
    double pos = q * (v.size() - 1);
    std::size_t i = static_cast<std::size_t>(pos);
    double f = pos - i;
    return i + 1 < v.size() ? v[i] * (1 - f) + v[i + 1] * f : v[i];
  };
  return {at(0.158655254), at(0.841344746)};
}

}  // namespace

BootstrapFit bootstrap_fit(const std::vector<std::vector<ScalingPoint>>& groups,
                           const ScalingFitter& fit, int replicates, std::uint64_t seed) {
  BootstrapFit out;
  std::vector<std::size_t> nonempty;
  for (std::size_t g = 0; g < groups.size(); ++g)
    if (!groups[g].empty()) nonempty.push_back(g);
  if (nonempty.empty()) return out;
  std::mt19937_64 rng(seed);
  std::vector<double> phi_c, z_c, alpha, beta;
  for (int b = 0; b < replicates; ++b) {
    std::vector<ScalingPoint> sample;
    std::uniform_int_distribution<std::size_t> pick_group(0, nonempty.size() - 1);
    for (std::size_t k = 0; k < nonempty.size(); ++k) {
      const auto& g = groups[nonempty[nonempty.size() > 1 ? pick_group(rng) : 0]];
      std::uniform_int_distribution<std::size_t> pick(0, g.size() - 1);
      for (std::size_t i = 0; i < g.size(); ++i) sample.push_back(g[pick(rng)]);
    }
    std::set<double> distinct;
    for (const auto& p : sample) distinct.insert(p.phi);
    // Four parameters per block need more than four distinct packings to mean anything.
    if (distinct.size() < 5) {
      ++out.failed;
      continue;
    }
    ScalingFit f = fit(sample);
    if (!f.ok) {
      ++out.failed;
      continue;
    }
    ++out.replicates;
    phi_c.push_back(f.phi_c), z_c.push_back(f.z_c), alpha.push_back(f.alpha),
        beta.push_back(f.beta);
  }
  out.phi_c = percentiles(phi_c);
  out.z_c = percentiles(z_c);
  out.alpha = percentiles(alpha);
  out.beta = percentiles(beta);
  return out;
}

}  // namespace jamlab::orch
