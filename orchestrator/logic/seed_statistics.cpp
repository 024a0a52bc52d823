#include "logic/seed_statistics.hpp"

#include <cmath>
#include <numbers>

namespace jamlab::orch {
namespace {

double t_density(double t, int dof) {
  double v = dof;
  double c =
      std::exp(std::lgamma((v + 1) / 2) - std::lgamma(v / 2)) / std::sqrt(v * std::numbers::pi);
  return c * std::pow(1 + t * t / v, -(v + 1) / 2);
}

// P(0 < T < x) by composite Simpson: the density is smooth and x stays below ~10 for the
// quantiles used here, so 2000 panels are far more than enough.
double t_half_cdf(double x, int dof) {
  const int n = 2000;
  double h = x / n, s = t_density(0, dof) + t_density(x, dof);
  for (int i = 1; i < n; ++i) s += (i % 2 ? 4 : 2) * t_density(i * h, dof);
  return s * h / 3;
}

}  // namespace

double student_t_quantile(double p, int dof) {
  if (p == 0.5) return 0;
  if (p < 0.5) return -student_t_quantile(1 - p, dof);
  double target = p - 0.5, lo = 0, hi = 1;
  while (t_half_cdf(hi, dof) < target && hi < 1e6) hi *= 2;
  for (int i = 0; i < 60; ++i) {
    double mid = 0.5 * (lo + hi);
    (t_half_cdf(mid, dof) < target ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

SeedSummary summarize_seeds(const std::vector<double>& values) {
  SeedSummary s;
  s.n = static_cast<int>(values.size());
  if (s.n == 0) return s;
  for (double v : values) s.mean += v;
  s.mean /= s.n;
  if (s.n == 1) return s;
  double ss = 0;
  for (double v : values) ss += (v - s.mean) * (v - s.mean);
  s.sd = std::sqrt(ss / (s.n - 1));
  s.se = s.sd / std::sqrt(static_cast<double>(s.n));
  s.ci68 = student_t_quantile(0.841344746, s.n - 1) * s.se;
  return s;
}

}  // namespace jamlab::orch
