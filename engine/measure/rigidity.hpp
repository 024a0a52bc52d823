#pragma once
// Maxwell counting: a necessary condition for a packing to be mechanically stable. After the
// rattlers are removed (find_rattlers), the contacts M' between the N' particles left must at
// least match their degrees of freedom in a periodic box (global translations excluded):
//   frictionless spheres: each contact one constraint, 3 (N' - 1) freedoms, plus the one more
//     contact a packing at positive pressure needs: M' >= 3 (N' - 1) + 1 (Goodrich, Liu and
//     Nagel, PRL 109, 095704 (2012));
//   frictional spheres: each contact three constraints, 6 N' - 3 freedoms: M' >= 2 N' - 1.
// A packing below the count ("hypostatic") has floppy modes: a pressure it still shows comes
// from creeping motion that relaxation has not finished, not from a rigid network.
#include <cstdint>

#include "measure/packing.hpp"

namespace jamlab::measure {

struct RigidityCount {
  std::int64_t particles = 0;  // N' (non-rattlers)
  std::int64_t contacts = 0;   // M' (between non-rattlers)
  std::int64_t needed = 0;     // the Maxwell count for N'
  bool rigid() const { return particles > 0 && contacts >= needed; }
};

RigidityCount count_rigidity(const Packing& packing);

}  // namespace jamlab::measure
