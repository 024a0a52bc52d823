#pragma once
// Orders particles along a Morton (Z-order) curve of their cells, so that particles close in
// space sit close in memory and the neighbour loop walks mostly cached data.
#include <cstdint>
#include <vector>

#include "core/periodic_box.hpp"
#include "core/vec3.hpp"

namespace jamlab {

// Permutation p such that positions[p[0]], positions[p[1]], ... follow the curve, with cells
// of edge at least `cell` [m]. Ties keep the original order, so the result is deterministic.
std::vector<std::uint32_t> morton_order(const std::vector<Vec3>& positions, const PeriodicBox& box,
                                        double cell);

}  // namespace jamlab
