#pragma once
// job.json's protocol.relax.method: how a packing is brought to rest at constant volume.
#include "contract/enum_names.hpp"

namespace jamlab::contract {

enum class RelaxMethod {
  damped_md,  // the paper's: global viscous damping on the translational velocity
  fire,       // FIRE minimisation (Bitzek et al. 2006), frictionless scenes only
};

inline constexpr std::array<EnumName<RelaxMethod>, 2> kRelaxMethodNames{{
    {RelaxMethod::damped_md, "damped_md"},
    {RelaxMethod::fire, "fire"},
}};

constexpr const char* name(RelaxMethod m) {
  return name_in(kRelaxMethodNames, m);
}
inline std::ostream& operator<<(std::ostream& o, RelaxMethod m) {
  return o << name(m);
}

}  // namespace jamlab::contract
