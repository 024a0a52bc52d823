#pragma once
// Tangential springs (the elastic Mindlin force of each contact), stored beside the neighbour
// list entry for entry, as LAMMPS GRANULAR does. A rebuild re-homes them by particle ids.
#include <vector>

#include "core/neighbour_list.hpp"
#include "core/vec3.hpp"

namespace jamlab {

struct SpringRecord {
  std::uint32_t i = 0, j = 0;  // i < j
  Vec3 force;                  // tangential force on i exerted by j [N]
};

class TangentialHistory {
 public:
  std::vector<Vec3> spring;  // aligned with NeighbourList::neighbour

  // Call after `list` was rebuilt from `old_list`: carries every spring whose pair is in both.
  // Rows of both lists are sorted by j, so each row is one merge.
  void rehome(const NeighbourList& old_list, const NeighbourList& list);
  void reset(const NeighbourList& list) { spring.assign(list.pairs(), Vec3{}); }

  // Non-zero springs as (i, j, force) records, in list order (for checkpoints and output).
  std::vector<SpringRecord> records(const NeighbourList& list) const;
  void restore(const NeighbourList& list, const std::vector<SpringRecord>& records);
};

}  // namespace jamlab
