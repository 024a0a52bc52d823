#include "measure/gamma_law_fit.hpp"

#include <cmath>
#include <unsupported/Eigen/SpecialFunctions>

namespace jamlab::measure {

namespace {

double digamma(double x) {
  return Eigen::numext::digamma(x);
}
double trigamma(double x) {
  return Eigen::numext::polygamma(1.0, x);
}

}  // namespace

std::optional<GammaLawFit> fit_gamma_law(const std::vector<double>& samples) {
  double sum = 0;
  double sum_log = 0;
  std::int64_t n = 0;
  for (double f : samples) {
    if (f > 0 && std::isfinite(f)) {
      sum += f;
      sum_log += std::log(f);
      ++n;
    }
  }
  if (n < 2) return std::nullopt;
  const double s = std::log(sum / n) - sum_log / n;  // >= 0 by Jensen, 0 when all equal
  if (!(s > 1e-12)) return std::nullopt;
  // Minka's closed-form start is within ~1.5%; Newton on the monotone equation then converges
  // in a few steps.
  double k = (3 - s + std::sqrt((s - 3) * (s - 3) + 24 * s)) / (12 * s);
  for (int iteration = 0; iteration < 100; ++iteration) {
    const double h = std::log(k) - digamma(k) - s;
    const double dh = 1 / k - trigamma(k);
    double next = k - h / dh;
    if (!(next > 0)) next = k / 2;
    const bool done = std::abs(next - k) <= 1e-14 * k;
    k = next;
    if (done) break;
  }
  GammaLawFit fit;
  fit.samples = n;
  fit.lambda = k - 1;
  fit.lambda_error = std::sqrt(k / (static_cast<double>(n) * (k * trigamma(k) - 1)));
  fit.a = std::exp(k * std::log(k) - std::lgamma(k));
  fit.a_error = fit.a * std::abs(std::log(k) + 1 - digamma(k)) * fit.lambda_error;
  return fit;
}

nlohmann::json to_json(const GammaLawFit& fit) {
  return {{"method", "maximum_likelihood"},   {"lambda", fit.lambda},
          {"lambda_error", fit.lambda_error}, {"a", fit.a},
          {"a_error", fit.a_error},           {"samples", fit.samples}};
}

}  // namespace jamlab::measure
