#include "measure/rigidity.hpp"

#include <vector>

#include "measure/coordination.hpp"

namespace jamlab::measure {

RigidityCount count_rigidity(const Packing& packing) {
  RigidityCount r;
  const std::vector<bool> removed = find_rattlers(packing, rattler_threshold(packing));
  for (bool gone : removed) r.particles += gone ? 0 : 1;
  for (const Contact& c : packing.contacts) r.contacts += !removed[c.i] && !removed[c.j];
  r.needed = packing.frictional() ? 2 * r.particles - 1 : 3 * (r.particles - 1) + 1;
  return r;
}

}  // namespace jamlab::measure
