#include "measure/coordination.hpp"

#include <vector>

#include "measure/json_nullable.hpp"

namespace jamlab::measure {

std::vector<int> contact_counts(const Packing& packing) {
  std::vector<int> count(packing.size(), 0);
  for (const Contact& c : packing.contacts) {
    ++count[c.i];
    ++count[c.j];
  }
  return count;
}

std::vector<bool> find_rattlers(const Packing& packing, int threshold) {
  const std::size_t n = packing.size();
  std::vector<int> count = contact_counts(packing);
  // Neighbour lists in compressed rows, so removal touches only the neighbours.
  std::vector<std::size_t> start(n + 1, 0);
  for (std::size_t p = 0; p < n; ++p) start[p + 1] = start[p] + count[p];
  std::vector<std::int64_t> neighbour(start[n]);
  std::vector<std::size_t> fill(start.begin(), start.end() - 1);
  for (const Contact& c : packing.contacts) {
    neighbour[fill[c.i]++] = c.j;
    neighbour[fill[c.j]++] = c.i;
  }
  std::vector<bool> removed(n, false);
  std::vector<std::size_t> pending;
  for (std::size_t p = 0; p < n; ++p) {
    if (count[p] < threshold) {
      removed[p] = true;
      pending.push_back(p);
    }
  }
  while (!pending.empty()) {
    const std::size_t p = pending.back();
    pending.pop_back();
    for (std::size_t k = start[p]; k < start[p + 1]; ++k) {
      const auto q = static_cast<std::size_t>(neighbour[k]);
      if (removed[q]) continue;
      if (--count[q] < threshold) {
        removed[q] = true;
        pending.push_back(q);
      }
    }
  }
  return removed;
}

int rattler_threshold(const Packing& packing) {
  return packing.frictional() ? 2 : 4;
}

CoordinationResult measure_coordination(const Packing& packing, bool rattler_removal) {
  CoordinationResult r;
  const std::vector<int> count = contact_counts(packing);
  r.particles = static_cast<std::int64_t>(packing.size());
  r.contacts = static_cast<std::int64_t>(packing.contacts.size());
  for (int c : count) r.floaters += c == 0;
  if (r.particles > 0) r.floater_fraction = static_cast<double>(r.floaters) / r.particles;
  if (r.contacts > 0) r.z = 2.0 * r.contacts / static_cast<double>(r.particles - r.floaters);
  r.rattler_removal = rattler_removal;
  if (!rattler_removal) return r;
  r.rattler_threshold = rattler_threshold(packing);
  const std::vector<bool> removed = find_rattlers(packing, r.rattler_threshold);
  for (std::size_t p = 0; p < packing.size(); ++p) {
    if (removed[p]) {
      r.rattlers += count[p] > 0;
    } else {
      ++r.particles_no_rattlers;
    }
  }
  for (const Contact& c : packing.contacts) {
    r.contacts_no_rattlers += !removed[c.i] && !removed[c.j];
  }
  if (r.particles_no_rattlers > 0) {
    r.z_no_rattlers = 2.0 * r.contacts_no_rattlers / static_cast<double>(r.particles_no_rattlers);
  }
  return r;
}

nlohmann::json to_json(const CoordinationResult& r) {
  nlohmann::json j = {{"particles", r.particles}, {"contacts", r.contacts},
                      {"floaters", r.floaters},   {"floater_fraction", r.floater_fraction},
                      {"z", nullable(r.z)},       {"rattler_removal", r.rattler_removal}};
  if (r.rattler_removal) {
    j["rattler_threshold"] = r.rattler_threshold;
    j["rattlers"] = r.rattlers;
    j["particles_no_rattlers"] = r.particles_no_rattlers;
    j["contacts_no_rattlers"] = r.contacts_no_rattlers;
    j["z_no_rattlers"] = nullable(r.z_no_rattlers);
  }
  return j;
}

}  // namespace jamlab::measure
