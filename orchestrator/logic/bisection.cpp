#include "logic/bisection.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <set>

namespace jamlab::orch {

std::vector<double> interior_points(double lo, double hi, int k) {
  std::vector<double> v;
  // Rounded to 1e-12 so job specs (and their hashes) read 0.645, not 0.6449999999999999.
  for (int i = 1; i <= k; ++i) v.push_back(round_phi(lo + (hi - lo) * i / (k + 1)));
  return v;
}

double round_phi(double phi) {
  return std::round(phi * 1e12) / 1e12;
}

namespace {

// Either finishes (width within tolerance, or no probes left) or schedules the next round.
RoundOutcome continue_or_finish(const BisectionParams& p, BisectionState s) {
  RoundOutcome out;
  double width = s.hi - s.lo;
  // Relative slack: (hi - lo) / 2^k rarely lands exactly on a tolerance written in decimal.
  if (width <= p.tolerance * (1 + 1e-9)) {
    s.status = "converged";
    s.phi_c = 0.5 * (s.lo + s.hi);
  } else if (s.probes >= p.max_probes) {
    s.status = "exhausted";
    s.phi_c = 0.5 * (s.lo + s.hi);
    s.message = fmt::format("max_probes ({}) reached with bracket width {:.3g} > tolerance {:.3g}",
                            p.max_probes, width, p.tolerance);
  } else {
    int k = std::min(p.probes_per_round, p.max_probes - s.probes);
    out.next_round = interior_points(s.lo, s.hi, k);
    s.probes += k;
    s.round += 1;
  }
  out.state = s;
  return out;
}

}  // namespace

RoundOutcome start_bisection(const BisectionParams& p) {
  BisectionState s;
  s.lo = p.lo;
  s.hi = p.hi;
  if (p.verify_bracket) {
    RoundOutcome out;
    s.probes = 2;
    out.state = s;
    out.next_round = {p.lo, p.hi};
    return out;
  }
  s.round = -1;  // continue_or_finish numbers the first interior round 0
  return continue_or_finish(p, s);
}

std::vector<std::pair<std::size_t, std::size_t>> find_anomalies(const std::vector<Probe>& probes) {
  std::vector<std::pair<std::size_t, std::size_t>> out;
  for (std::size_t i = 0; i < probes.size(); ++i)
    for (std::size_t j = 0; j < probes.size(); ++j)
      if (probes[i].jammed.value_or(false) && probes[j].jammed.has_value() && !*probes[j].jammed &&
          probes[i].phi < probes[j].phi)
        out.emplace_back(i, j);
  return out;
}

namespace {

// The anomalous pairs that involve a probe of this round; pairs among earlier probes were
// counted when their own round was applied.
struct RoundAnomalies {
  int new_pairs = 0;
  std::set<std::size_t> flagged;  // indices into the round's probes
};

RoundAnomalies round_anomalies(const std::vector<Probe>& round, const std::vector<Probe>& earlier) {
  std::vector<Probe> all = earlier;
  all.insert(all.end(), round.begin(), round.end());
  RoundAnomalies a;
  for (auto [i, j] : find_anomalies(all)) {
    bool in_round_i = i >= earlier.size(), in_round_j = j >= earlier.size();
    if (!in_round_i && !in_round_j) continue;  // counted when that round was applied
    ++a.new_pairs;
    if (in_round_i) a.flagged.insert(i - earlier.size());
    if (in_round_j) a.flagged.insert(j - earlier.size());
  }
  return a;
}

// The bisection ends here, schedules nothing, and says why.
RoundOutcome stopped(BisectionState s, const std::string& status, std::string message) {
  s.status = status;
  s.message = std::move(message);
  return RoundOutcome{s, {}, {}};
}

// Round 0 of a verified bracket probes lo and hi themselves: lo must come out unjammed and hi
// jammed, or there is nothing inside the bracket to bisect.
RoundOutcome verify_bracket(const BisectionParams& p, const BisectionState& s,
                            const std::vector<Probe>& round) {
  std::optional<bool> lo_j, hi_j;
  for (const auto& pr : round) {
    if (pr.phi == p.lo) lo_j = pr.jammed;
    if (pr.phi == p.hi) hi_j = pr.jammed;
  }
  if (!lo_j || !hi_j) {
    return stopped(
        s, "failed",
        fmt::format("the probe at {} failed; the bracket cannot be verified", !lo_j ? p.lo : p.hi));
  }
  if (*lo_j && !*hi_j) {
    return stopped(
        s, "no_bracket",
        fmt::format("non-monotone: jammed at lo = {} but unjammed at hi = {}", p.lo, p.hi));
  }
  if (*lo_j) {
    return stopped(s, "no_bracket",
                   fmt::format("jammed at lo = {}: phi_c is below the bracket", p.lo));
  }
  if (!*hi_j) {
    return stopped(s, "no_bracket",
                   fmt::format("unjammed at hi = {}: phi_c is above the bracket", p.hi));
  }
  return continue_or_finish(p, s);
}

// The bracket shrunk to the lowest jammed probe and, below it, the highest unjammed one.
BisectionState narrow_bracket(BisectionState s, const std::vector<Probe>& known) {
  double hi = s.hi, lo = s.lo;
  for (const auto& pr : known)
    if (*pr.jammed && pr.phi < hi) hi = pr.phi;
  for (const auto& pr : known)
    if (!*pr.jammed && pr.phi > lo && pr.phi < hi) lo = pr.phi;
  s.lo = lo;
  s.hi = hi;
  return s;
}

}  // namespace

RoundOutcome apply_round(const BisectionParams& p, const BisectionState& s0,
                         const std::vector<Probe>& round, const std::vector<Probe>& earlier) {
  BisectionState s = s0;
  const RoundAnomalies anomalies = round_anomalies(round, earlier);
  s.anomalies += anomalies.new_pairs;
  auto finish = [&](RoundOutcome out) {
    out.anomalous.assign(anomalies.flagged.begin(), anomalies.flagged.end());
    return out;
  };

  std::vector<Probe> known;
  for (const auto& pr : round)
    if (pr.jammed) known.push_back(pr);
  if (known.empty())
    return finish(stopped(s, "failed", fmt::format("every probe of round {} failed", s.round)));

  bool verification = p.verify_bracket && s.round == 0;
  if (verification) return finish(verify_bracket(p, s, round));
  return finish(continue_or_finish(p, narrow_bracket(s, known)));
}

}  // namespace jamlab::orch
