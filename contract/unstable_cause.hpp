#pragma once
// Why a run was stopped as unstable (result.json "unstable_cause"), a code a stability map can
// chart.
#include "contract/enum_names.hpp"

namespace jamlab::contract {

enum class UnstableCause {
  time_step,   // omega_max dt >= 2, caught before any garbage
  overlap,     // xi / R beyond the model's validity (protocol.max_overlap_ratio)
  runaway,     // a particle crossed a tenth of a radius in one step
  non_finite,  // NaN or infinity
};

inline constexpr std::array<EnumName<UnstableCause>, 4> kUnstableCauseNames{{
    {UnstableCause::time_step, "time_step"},
    {UnstableCause::overlap, "overlap"},
    {UnstableCause::runaway, "runaway"},
    {UnstableCause::non_finite, "non_finite"},
}};

constexpr const char* name(UnstableCause c) {
  return name_in(kUnstableCauseNames, c);
}
inline std::ostream& operator<<(std::ostream& o, UnstableCause c) {
  return o << name(c);
}

}  // namespace jamlab::contract
