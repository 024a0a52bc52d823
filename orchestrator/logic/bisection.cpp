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

RoundOutcome apply_round(const BisectionParams& p, const BisectionState& s0,
                         const std::vector<Probe>& round, const std::vector<Probe>& earlier) {
  BisectionState s = s0;
  std::vector<Probe> all = earlier;
  all.insert(all.end(), round.begin(), round.end());
  std::set<std::size_t> flagged;
  int new_pairs = 0;
  for (auto [i, j] : find_anomalies(all)) {
    bool in_round_i = i >= earlier.size(), in_round_j = j >= earlier.size();
    if (!in_round_i && !in_round_j) continue;  // counted when that round was applied
    ++new_pairs;
    if (in_round_i) flagged.insert(i - earlier.size());
    if (in_round_j) flagged.insert(j - earlier.size());
  }
  s.anomalies += new_pairs;
  auto finish = [&](RoundOutcome out) {
    out.anomalous.assign(flagged.begin(), flagged.end());
    return out;
  };

  std::vector<Probe> known;
  for (const auto& pr : round)
    if (pr.jammed) known.push_back(pr);
  if (known.empty()) {
    s.status = "failed";
    s.message = fmt::format("every probe of round {} failed", s.round);
    return finish(RoundOutcome{s, {}, {}});
  }

  bool verification = p.verify_bracket && s.round == 0;
  if (verification) {
    std::optional<bool> lo_j, hi_j;
    for (const auto& pr : round) {
      if (pr.phi == p.lo) lo_j = pr.jammed;
      if (pr.phi == p.hi) hi_j = pr.jammed;
    }
    if (!lo_j || !hi_j) {
      s.status = "failed";
      s.message = fmt::format("the probe at {} failed; the bracket cannot be verified",
                              !lo_j ? p.lo : p.hi);
      return finish(RoundOutcome{s, {}, {}});
    }
    if (*lo_j && !*hi_j) {
      s.status = "no_bracket";
      s.message =
          fmt::format("non-monotone: jammed at lo = {} but unjammed at hi = {}", p.lo, p.hi);
      return finish(RoundOutcome{s, {}, {}});
    }
    if (*lo_j) {
      s.status = "no_bracket";
      s.message = fmt::format("jammed at lo = {}: phi_c is below the bracket", p.lo);
      return finish(RoundOutcome{s, {}, {}});
    }
    if (!*hi_j) {
      s.status = "no_bracket";
      s.message = fmt::format("unjammed at hi = {}: phi_c is above the bracket", p.hi);
      return finish(RoundOutcome{s, {}, {}});
    }
    return finish(continue_or_finish(p, s));
  }

  double hi = s.hi, lo = s.lo;
  for (const auto& pr : known)
    if (*pr.jammed && pr.phi < hi) hi = pr.phi;
  for (const auto& pr : known)
    if (!*pr.jammed && pr.phi > lo && pr.phi < hi) lo = pr.phi;
  s.lo = lo;
  s.hi = hi;
  return finish(continue_or_finish(p, s));
}

}  // namespace jamlab::orch
