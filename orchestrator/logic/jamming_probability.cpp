#include "logic/jamming_probability.hpp"

#include <fmt/format.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>

#include "logic/seed_statistics.hpp"

namespace jamlab::orch {
namespace {

double norm_cdf(double x) {
  return 0.5 * std::erfc(-x / std::numbers::sqrt2);
}
double norm_pdf(double x) {
  return std::exp(-0.5 * x * x) / std::sqrt(2 * std::numbers::pi);
}

// Per-probe log-likelihood derivatives of the probit in the linear predictor eta = a + b phi:
// d/d eta and -d^2/d eta^2 (the latter is positive: the probit likelihood is log-concave).
struct Derivs {
  double g = 0, h = 0, ll = 0;
};
Derivs derivs(double eta, bool y) {
  double s = y ? 1 : -1;
  double z = s * eta;
  // lambda = phi(z) / Phi(z), evaluated stably for very negative z through erfcx-like Mills
  // ratio: for z < -30 it is ~ -z.
  double cdf = norm_cdf(z);
  double lam = cdf > 1e-300 ? norm_pdf(z) / cdf : -z;
  Derivs d;
  d.ll = cdf > 1e-300 ? std::log(cdf) : -0.5 * z * z;
  d.g = s * lam;
  d.h = lam * (z + lam);
  return d;
}

// Maximum likelihood (a, b) of the probit eta = a + b (phi - centre), Newton with a line search,
// b held at b_max once it reaches it (at_bound).
Eigen::Vector2d maximise_probit(const std::vector<LabelledProbe>& probes, double centre,
                                double b_max, Eigen::Vector2d x, bool& at_bound) {
  at_bound = false;
  auto loglik = [&](const Eigen::Vector2d& v) {
    double ll = 0;
    for (const auto& p : probes) ll += derivs(v[0] + v[1] * (p.phi - centre), p.jammed).ll;
    return ll;
  };
  for (int it = 0; it < 200; ++it) {
    Eigen::Vector2d g = Eigen::Vector2d::Zero();
    Eigen::Matrix2d h = Eigen::Matrix2d::Zero();
    for (const auto& p : probes) {
      double u = p.phi - centre;
      Derivs d = derivs(x[0] + x[1] * u, p.jammed);
      Eigen::Vector2d j(1, u);
      g += d.g * j;
      h += d.h * j * j.transpose();
    }
    Eigen::Vector2d step;
    if (at_bound) {
      step = Eigen::Vector2d(g[0] / std::max(h(0, 0), 1e-300), 0);
    } else {
      h += 1e-12 * Eigen::Matrix2d::Identity() * std::max(1.0, h.trace());
      step = h.ldlt().solve(g);
    }
    double ll0 = loglik(x), t = 1;
    Eigen::Vector2d next = x + step;
    if (next[1] > b_max) next[1] = b_max, at_bound = true;
    while (loglik(next) < ll0 - 1e-12 && t > 1e-8) {
      t *= 0.5;
      next = x + t * step;
      next[1] = std::min(next[1], b_max);
    }
    bool done = (next - x).cwiseAbs().maxCoeff() < 1e-10 * std::max(1.0, x.cwiseAbs().maxCoeff());
    x = next;
    if (done) break;
  }
  return x;
}

}  // namespace

JammingWindow fit_jamming_window(const std::vector<LabelledProbe>& probes, double min_width) {
  JammingWindow r;
  r.probes = static_cast<int>(probes.size());
  std::map<int, int> cluster_index;
  for (const auto& p : probes) cluster_index.emplace(p.cluster, 0);
  r.clusters = static_cast<int>(cluster_index.size());
  int k = 0;
  for (auto& [c, i] : cluster_index) i = k++;
  double max_unjammed = -INFINITY, min_jammed = INFINITY, lo = INFINITY, hi = -INFINITY;
  for (const auto& p : probes) {
    if (p.jammed)
      min_jammed = std::min(min_jammed, p.phi);
    else
      max_unjammed = std::max(max_unjammed, p.phi);
    lo = std::min(lo, p.phi), hi = std::max(hi, p.phi);
  }
  if (!std::isfinite(max_unjammed) || !std::isfinite(min_jammed)) {
    r.message = "needs at least one jammed and one unjammed probe";
    return r;
  }
  // w >= min_width / 2 keeps separable data finite: the likelihood would push w to 0.
  const double b_max = 2.0 / std::max(min_width, 1e-12);
  const double centre = 0.5 * (lo + hi);
  // Parameters (a, b) of eta = a + b (phi - centre); centring keeps the Hessian well scaled.
  bool at_bound = false;
  const Eigen::Vector2d x =
      maximise_probit(probes, centre, b_max,
                      Eigen::Vector2d(0, std::min(b_max, 2.0 / std::max(hi - lo, 1e-9))), at_bound);
  if (!(x[1] > 0)) {
    r.message = "the probes fall as often below phi_c as above it: no rising window";
    return r;
  }
  r.unresolved = min_jammed > max_unjammed;
  // Cluster-robust (sandwich) covariance with seeds as clusters, CR1 factor K / (K - 1): the
  // probes of one compression share one random start, so the model's own information would
  // count each near-threshold probe of a seed as a fresh draw.
  Eigen::Matrix2d h = Eigen::Matrix2d::Zero(), meat = Eigen::Matrix2d::Zero();
  std::vector<Eigen::Vector2d> score(r.clusters, Eigen::Vector2d::Zero());
  for (const auto& p : probes) {
    double u = p.phi - centre;
    Derivs d = derivs(x[0] + x[1] * u, p.jammed);
    Eigen::Vector2d j(1, u);
    h += d.h * j * j.transpose();
    score[cluster_index[p.cluster]] += d.g * j;
  }
  for (const auto& s : score) meat += s * s.transpose();
  double mu = centre - x[0] / x[1];
  Eigen::Vector2d grad(-1 / x[1], x[0] / (x[1] * x[1]));  // d mu / d(a, b)
  double var = 0;
  if (r.unresolved || at_bound) {
    // b sits on its bound: only a is free, and phi_half is known to within the gap.
    double gap = std::max(min_jammed - max_unjammed, 0.0);
    // Unresolved: every phi in the gap fits the probes equally well, so phi_half is uniform
    // over it.
    if (r.unresolved)
      mu = 0.5 * (min_jammed + max_unjammed), var = gap * gap / 12;
    else
      var = h(0, 0) > 0 ? 1 / (x[1] * x[1] * h(0, 0)) : 0;
  } else {
    Eigen::Matrix2d hinv = h.inverse();
    double cr1 = r.clusters > 1 ? static_cast<double>(r.clusters) / (r.clusters - 1) : 1;
    Eigen::Matrix2d cov = r.clusters > 1 ? Eigen::Matrix2d(cr1 * hinv * meat * hinv) : hinv;
    var = grad.dot(cov * grad);
  }
  r.phi_half = mu;
  r.phi_half_se = std::sqrt(std::max(var, 0.0));
  r.phi_half_ci68 =
      (r.clusters > 1 ? student_t_quantile(0.841344746, r.clusters - 1) : 1.0) * r.phi_half_se;
  r.width = 2 / x[1];
  r.ok = std::isfinite(r.phi_half) && std::isfinite(r.width);
  // At the bound the window is no wider than the resolution: an upper bound as well.
  r.unresolved = r.unresolved || at_bound;
  if (r.unresolved)
    r.message =
        fmt::format("no probe contradicts another: the window is narrower than {:.2g}", r.width);
  else if (at_bound)
    r.message = fmt::format("window at the resolution bound {:.2g}", r.width);
  return r;
}

}  // namespace jamlab::orch
