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

// Each seed's cluster number mapped to 0..K-1, in increasing order.
std::map<int, int> index_clusters(const std::vector<LabelledProbe>& probes) {
  std::map<int, int> cluster_index;
  for (const auto& p : probes) cluster_index.emplace(p.cluster, 0);
  int k = 0;
  for (auto& [c, i] : cluster_index) i = k++;
  return cluster_index;
}

// Where the probes lie: their whole range, and the edges of the jammed and unjammed sets
// (infinite when a set is empty).
struct ProbeSpan {
  double max_unjammed = -INFINITY, min_jammed = INFINITY, lo = INFINITY, hi = -INFINITY;
};

ProbeSpan span_of(const std::vector<LabelledProbe>& probes) {
  ProbeSpan s;
  for (const auto& p : probes) {
    if (p.jammed)
      s.min_jammed = std::min(s.min_jammed, p.phi);
    else
      s.max_unjammed = std::max(s.max_unjammed, p.phi);
    s.lo = std::min(s.lo, p.phi), s.hi = std::max(s.hi, p.phi);
  }
  return s;
}

// The two halves of the sandwich at x: the bread h, the information of (a, b), and the meat,
// the sum over seeds of the outer product of each seed's total score.
struct Sandwich {
  Eigen::Matrix2d h = Eigen::Matrix2d::Zero(), meat = Eigen::Matrix2d::Zero();
};

Sandwich sandwich_at(const std::vector<LabelledProbe>& probes,
                     const std::map<int, int>& cluster_index, double centre,
                     const Eigen::Vector2d& x) {
  Sandwich sw;
  std::vector<Eigen::Vector2d> score(cluster_index.size(), Eigen::Vector2d::Zero());
  for (const auto& p : probes) {
    double u = p.phi - centre;
    Derivs d = derivs(x[0] + x[1] * u, p.jammed);
    Eigen::Vector2d j(1, u);
    sw.h += d.h * j * j.transpose();
    score[cluster_index.at(p.cluster)] += d.g * j;
  }
  for (const auto& s : score) sw.meat += s * s.transpose();
  return sw;
}

// Variance of phi_half (gradient `grad` in (a, b)) from the CR1 sandwich; a single cluster
// has no spread between seeds to measure, and falls back to the model's own information.
double robust_variance(const Sandwich& sw, int clusters, const Eigen::Vector2d& grad) {
  Eigen::Matrix2d hinv = sw.h.inverse();
  double cr1 = clusters > 1 ? static_cast<double>(clusters) / (clusters - 1) : 1;
  Eigen::Matrix2d cov = clusters > 1 ? Eigen::Matrix2d(cr1 * hinv * sw.meat * hinv) : hinv;
  return grad.dot(cov * grad);
}

}  // namespace

JammingWindow fit_jamming_window(const std::vector<LabelledProbe>& probes, double min_width) {
  JammingWindow r;
  r.probes = static_cast<int>(probes.size());
  const std::map<int, int> cluster_index = index_clusters(probes);
  r.clusters = static_cast<int>(cluster_index.size());
  const ProbeSpan span = span_of(probes);
  if (!std::isfinite(span.max_unjammed) || !std::isfinite(span.min_jammed)) {
    r.message = "needs at least one jammed and one unjammed probe";
    return r;
  }
  // w >= min_width / 2 keeps separable data finite: the likelihood would push w to 0.
  const double b_max = 2.0 / std::max(min_width, 1e-12);
  const double centre = 0.5 * (span.lo + span.hi);
  // Parameters (a, b) of eta = a + b (phi - centre); centring keeps the Hessian well scaled.
  bool at_bound = false;
  const Eigen::Vector2d x = maximise_probit(
      probes, centre, b_max,
      Eigen::Vector2d(0, std::min(b_max, 2.0 / std::max(span.hi - span.lo, 1e-9))), at_bound);
  if (!(x[1] > 0)) {
    r.message = "the probes fall as often below phi_c as above it: no rising window";
    return r;
  }
  r.unresolved = span.min_jammed > span.max_unjammed;
  // Cluster-robust (sandwich) covariance with seeds as clusters, CR1 factor K / (K - 1): the
  // probes of one compression share one random start, so the model's own information would
  // count each near-threshold probe of a seed as a fresh draw.
  const Sandwich sw = sandwich_at(probes, cluster_index, centre, x);
  double mu = centre - x[0] / x[1];
  Eigen::Vector2d grad(-1 / x[1], x[0] / (x[1] * x[1]));  // d mu / d(a, b)
  double var = 0;
  if (r.unresolved || at_bound) {
    // b sits on its bound: only a is free, and phi_half is known to within the gap.
    double gap = std::max(span.min_jammed - span.max_unjammed, 0.0);
    // Unresolved: every phi in the gap fits the probes equally well, so phi_half is uniform
    // over it.
    if (r.unresolved)
      mu = 0.5 * (span.min_jammed + span.max_unjammed), var = gap * gap / 12;
    else
      var = sw.h(0, 0) > 0 ? 1 / (x[1] * x[1] * sw.h(0, 0)) : 0;
  } else {
    var = robust_variance(sw, r.clusters, grad);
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
