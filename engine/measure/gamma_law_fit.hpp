#pragma once
// Fit of the paper's force law P(f) = a f^lambda exp(-(1 + lambda) f) (f = force / mean).
// It is a Gamma density of shape k = 1 + lambda and rate k, with a = k^k / Gamma(k) fixed by
// normalisation. We fit by maximum likelihood on the samples rather than by least squares on
// a histogram: it needs no binning choice, and its asymptotic standard errors are honest.
#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <vector>

namespace jamlab::measure {

struct GammaLawFit {
  double lambda = 0;         // dimensionless
  double lambda_error = 0;   // one standard error, from the Fisher information
  double a = 0;              // k^k / Gamma(k)
  double a_error = 0;        // propagated from lambda_error
  std::int64_t samples = 0;  // positive samples used (zeros have no likelihood under the law)
};

// `samples` are force magnitudes in any unit (the shape estimate is scale free: it solves
// log k - digamma(k) = log(mean f) - mean(log f) over the positive samples, which is also the
// two-parameter Gamma MLE). Var(k) = k / (n (k trigamma(k) - 1)). Unset when fewer than two
// positive samples or all equal (lambda would be infinite).
std::optional<GammaLawFit> fit_gamma_law(const std::vector<double>& samples);

// {"method": "maximum_likelihood", "lambda", "lambda_error", "a", "a_error", "samples"}
nlohmann::json to_json(const GammaLawFit& fit);

}  // namespace jamlab::measure
