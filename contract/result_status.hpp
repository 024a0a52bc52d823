#pragma once
// result.json's "status" (docs/worker-contract.md).
#include "contract/enum_names.hpp"

namespace jamlab::contract {

enum class ResultStatus { converged, not_converged, unstable, error, yielded };

inline constexpr std::array<EnumName<ResultStatus>, 5> kResultStatusNames{{
    {ResultStatus::converged, "converged"},
    {ResultStatus::not_converged, "not_converged"},
    {ResultStatus::unstable, "unstable"},
    {ResultStatus::error, "error"},
    {ResultStatus::yielded, "yielded"},
}};

constexpr const char* name(ResultStatus s) {
  return name_in(kResultStatusNames, s);
}
inline std::ostream& operator<<(std::ostream& o, ResultStatus s) {
  return o << name(s);
}
inline std::optional<ResultStatus> parse_result_status(std::string_view s) {
  return parse_in(kResultStatusNames, s);
}

// A relaxed packing whose scalars and measurements are results (not_converged only hit
// relax.max_steps first).
constexpr bool holds_packing(ResultStatus s) {
  return s == ResultStatus::converged || s == ResultStatus::not_converged;
}

}  // namespace jamlab::contract
