#pragma once
// Packings built by hand for the tests: periodic lattices with equal small overlaps and equal
// repulsive forces, and bare contact graphs.
#include <utility>
#include <vector>

#include "measure/packing.hpp"

namespace jamlab::measure::testing {

// Contacts between all pairs closer than `contact_distance` (+ a rounding tolerance) under the
// minimum image, radius = contact_distance / 2 + overlap, normal force `force` [N] repulsive.
Packing lattice_packing(std::vector<Vec> positions, double box, double contact_distance,
                        double overlap, double force);

// cells^3 cubic cells of edge a [m]: one particle each, 6 contacts at distance a.
Packing simple_cubic(int cells, double a, double overlap, double force);

// cells^3 cubic cells of edge a [m]: four particles each, 12 contacts at distance a / sqrt(2).
Packing fcc(int cells, double a, double overlap, double force);

// n particles spread in a box, contacts exactly the given pairs, unit normal forces.
Packing graph_packing(int n, const std::vector<std::pair<int, int>>& edges, double friction);

}  // namespace jamlab::measure::testing
