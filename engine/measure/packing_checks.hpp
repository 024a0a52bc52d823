#pragma once
// Consistency of a Packing: the measurements index arrays by contact ends and assume matching
// sizes, so they check once up front instead of reading out of bounds.
#include "measure/packing.hpp"

namespace jamlab::measure {

// Throws std::invalid_argument naming the first inconsistency (box <= 0, array sizes,
// non-finite positions, negative radii, contact ends out of range or equal, negative friction).
void check_packing(const Packing& packing);

}  // namespace jamlab::measure
