#pragma once
// result.json's "classification" of a relaxed packing: null when the run holds no packing.
#include "contract/enum_names.hpp"

namespace jamlab::contract {

enum class Classification { jammed, unjammed };

inline constexpr std::array<EnumName<Classification>, 2> kClassificationNames{{
    {Classification::jammed, "jammed"},
    {Classification::unjammed, "unjammed"},
}};

constexpr const char* name(Classification c) {
  return name_in(kClassificationNames, c);
}
inline std::ostream& operator<<(std::ostream& o, Classification c) {
  return o << name(c);
}
inline std::optional<Classification> parse_classification(std::string_view s) {
  return parse_in(kClassificationNames, s);
}

}  // namespace jamlab::contract
