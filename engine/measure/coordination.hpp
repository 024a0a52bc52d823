#pragma once
// Coordination number of the contact network (paper, section III.C.1), with and without the
// rattlers that carry no stable load.
#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <vector>

#include "measure/packing.hpp"

namespace jamlab::measure {

struct CoordinationResult {
  std::int64_t particles = 0;    // N
  std::int64_t contacts = 0;     // M
  std::int64_t floaters = 0;     // particles without any contact
  double floater_fraction = 0;   // floaters / N (0 when N = 0)
  std::optional<double> z;       // 2 M / N_c, N_c = N - floaters; unset when M = 0
  bool rattler_removal = false;  // whether the fields below were computed
  int rattler_threshold = 0;     // fewer contacts than this makes a rattler: 4, or 2 if mu > 0
  std::int64_t rattlers = 0;     // removed particles that had contacts (floaters not counted)
  std::int64_t particles_no_rattlers = 0;  // N' = particles left after removal
  std::int64_t contacts_no_rattlers = 0;   // M' = contacts between the particles left
  std::optional<double> z_no_rattlers;     // 2 M' / N'; unset when N' = 0
};

// Number of contacts of each particle.
std::vector<int> contact_counts(const Packing& packing);

// True for every particle removed by iterated rattler removal: particles with fewer than
// `threshold` contacts are removed, their neighbours lose a contact, repeat until none is
// left. The survivors are the network's `threshold`-core, unique whatever the removal order.
// Floaters are always removed.
std::vector<bool> find_rattlers(const Packing& packing, int threshold);

// Rattler threshold of the paper's counting: 4 frictionless, 2 frictional.
int rattler_threshold(const Packing& packing);

CoordinationResult measure_coordination(const Packing& packing, bool rattler_removal);

// Field names as in the struct; unset values null; the no-rattler fields only when computed.
nlohmann::json to_json(const CoordinationResult& result);

}  // namespace jamlab::measure
