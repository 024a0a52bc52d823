#pragma once
// job.json's protocol.start.kind: where a run's particles come from.
#include "contract/enum_names.hpp"

namespace jamlab::contract {

enum class StartKind {
  random,      // random non-overlapping placement at protocol.phi_start
  extxyz,      // an extended-XYZ file (protocol.start.path)
  checkpoint,  // a worker checkpoint (protocol.start.path), to branch or to resume
};

inline constexpr std::array<EnumName<StartKind>, 3> kStartKindNames{{
    {StartKind::random, "random"},
    {StartKind::extxyz, "extxyz"},
    {StartKind::checkpoint, "checkpoint"},
}};

constexpr const char* name(StartKind k) {
  return name_in(kStartKindNames, k);
}
inline std::ostream& operator<<(std::ostream& o, StartKind k) {
  return o << name(k);
}

}  // namespace jamlab::contract
