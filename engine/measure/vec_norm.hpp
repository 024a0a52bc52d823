#pragma once
#include <cmath>

#include "measure/packing.hpp"

namespace jamlab::measure {

// Euclidean length, in the unit of the components.
inline double norm(const Vec& v) {
  return std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
}

}  // namespace jamlab::measure
