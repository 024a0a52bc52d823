#pragma once
#include <algorithm>

namespace jamlab {

// What one force evaluation measured on the way, at no extra pass. Only what the run needs
// every step: the virial trace gives the pressure for the relaxation monitor; the full stress
// tensor and the elastic energy are read-only computes of the state (snapshot.hpp).
struct ForceTally {
  double virial_trace = 0;  // sum over contacts of branch . F [N m]
  long contacts = 0;
  double max_overlap_ratio = 0;  // max over contacts of xi / min(R_i, R_j)
  double max_overlap = 0;        // max xi [m]

  // Merges the tally of another set of contacts (another batch, another thread's rows).
  void add(const ForceTally& o) {
    virial_trace += o.virial_trace;
    contacts += o.contacts;
    max_overlap = std::max(max_overlap, o.max_overlap);
    max_overlap_ratio = std::max(max_overlap_ratio, o.max_overlap_ratio);
  }
};

}  // namespace jamlab
