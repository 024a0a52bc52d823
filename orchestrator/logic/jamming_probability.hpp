#pragma once
// Near phi_c jamming is probabilistic: over random starts the fraction of packings that jam
// rises from 0 to 1 over a window that narrows with N (O'Hern et al., PRE 68, 011306 (2003),
// Sec. III). This fits that fraction to every probe of every seed of an ensemble,
//   P(jammed | phi) = Phi((phi - phi_half) / w),
// by maximum likelihood (probit), and reports phi_half, where the probability is 1/2, and the
// window 2w, the span from P = 0.16 to P = 0.84.
#include <string>
#include <vector>

namespace jamlab::orch {

struct LabelledProbe {
  double phi = 0;
  bool jammed = false;
  int cluster = 0;  // the seed: probes of one compression are not independent draws
};

struct JammingWindow {
  bool ok = false;
  std::string message;
  double phi_half = 0;
  double phi_half_se = 0;    // cluster-robust (by seed), small-sample corrected
  double phi_half_ci68 = 0;  // t_{0.8413, K-1} * se with K clusters
  double width = 0;          // 2w, in phi
  // True when the window is narrower than the probes resolve, so that width is the resolution
  // given, an upper bound: when no probe contradicts another (every jammed one above every
  // unjammed one; phi_half is then the middle of the gap), or when the fit ends on the bound.
  bool unresolved = false;
  int probes = 0, clusters = 0;
};

// min_width: the narrowest window worth resolving (the bisection tolerance); it bounds w from
// below so that separable data give a finite answer.
JammingWindow fit_jamming_window(const std::vector<LabelledProbe>& probes, double min_width);

}  // namespace jamlab::orch
