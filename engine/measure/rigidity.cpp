#include "measure/rigidity.hpp"

#include "measure/coordination.hpp"

namespace jamlab::measure {

RigidityCount count_rigidity(const Packing& packing) {
  // The non-rattler network is the coordination measurement's; only the count is new here.
  const CoordinationResult c = measure_coordination(packing, true);
  RigidityCount r;
  r.particles = c.particles_no_rattlers;
  r.contacts = c.contacts_no_rattlers;
  r.needed = packing.frictional() ? 2 * r.particles - 1 : 3 * (r.particles - 1) + 1;
  return r;
}

}  // namespace jamlab::measure
