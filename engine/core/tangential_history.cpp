#include "core/tangential_history.hpp"

#include <stdexcept>
#include <string>

namespace jamlab {

void TangentialHistory::rehome(const NeighbourList& old_list, const NeighbourList& list) {
  std::vector<Vec3> fresh(list.pairs(), Vec3{});
  const std::size_t n = list.row_start.size() - 1;
  for (std::size_t i = 0; i < n; ++i) {
    std::size_t a = old_list.row_start[i], a_end = old_list.row_start[i + 1];
    const std::size_t b_end = list.row_start[i + 1];
    for (std::size_t b = list.row_start[i]; b < b_end && a < a_end; ++b) {
      while (a < a_end && old_list.neighbour[a] < list.neighbour[b]) ++a;
      if (a < a_end && old_list.neighbour[a] == list.neighbour[b]) fresh[b] = spring[a];
    }
  }
  spring.swap(fresh);
}

std::vector<SpringRecord> TangentialHistory::records(const NeighbourList& list) const {
  std::vector<SpringRecord> out;
  const std::size_t n = list.row_start.size() - 1;
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t k = list.row_start[i]; k < list.row_start[i + 1]; ++k)
      if (!(spring[k] == Vec3{}))
        out.push_back({static_cast<std::uint32_t>(i), list.neighbour[k], spring[k]});
  return out;
}

void TangentialHistory::restore(const NeighbourList& list,
                                const std::vector<SpringRecord>& records) {
  reset(list);
  for (const SpringRecord& r : records) {
    std::size_t k = list.row_start[r.i], end = list.row_start[r.i + 1];
    while (k < end && list.neighbour[k] != r.j) ++k;
    if (k == end)
      throw std::runtime_error("checkpoint spring for pair (" + std::to_string(r.i) + ", " +
                               std::to_string(r.j) + ") has no neighbour-list entry");
    spring[k] = r.force;
  }
}

}  // namespace jamlab
