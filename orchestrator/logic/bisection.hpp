#pragma once
// Bisection on phi as pure functions of the probes seen so far, so the controller can rebuild
// its state from the database and tests can drive it without running anything.
// A round is a set of probes run together: {lo, hi} first (when verifying the bracket), then
// probes_per_round points spaced evenly inside the bracket (one point: plain halving).
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace jamlab::orch {

struct Probe {
  double phi = 0;
  std::optional<bool> jammed;  // nullopt: the probe's job failed
};

struct BisectionParams {
  double lo = 0, hi = 0, tolerance = 0;
  int max_probes = 20;
  int probes_per_round = 1;
  bool verify_bracket = true;
};

struct BisectionState {
  double lo = 0, hi = 0;
  int probes = 0;                  // probes requested so far
  int round = 0;                   // the round now running (or last run)
  std::string status = "running";  // running, converged, exhausted, no_bracket, failed
  std::optional<double> phi_c;
  int anomalies = 0;
  std::string message;
};

struct RoundOutcome {
  BisectionState state;
  std::vector<double> next_round;      // phis to probe next (empty when finished)
  std::vector<std::size_t> anomalous;  // indices into the round's probes
};

// phi rounded to 12 decimals: far below any tolerance, and it keeps specs readable.
double round_phi(double phi);

// k points splitting (lo, hi) into k + 1 equal intervals.
std::vector<double> interior_points(double lo, double hi, int k);

// The state and first round of a new bisection.
RoundOutcome start_bisection(const BisectionParams& p);

// Consumes one finished round. `earlier` are all probes of previous rounds (for anomalies).
RoundOutcome apply_round(const BisectionParams& p, const BisectionState& s,
                         const std::vector<Probe>& round, const std::vector<Probe>& earlier);

// Pairs (i, j) with probes[i] jammed at a lower phi than the unjammed probes[j]: the
// non-monotone answers that bisection assumes away and must not hide.
std::vector<std::pair<std::size_t, std::size_t>> find_anomalies(const std::vector<Probe>& probes);

}  // namespace jamlab::orch
