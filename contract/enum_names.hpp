#pragma once
// The spelling of each contract enum in job.json and result.json: one table per enum, so that
// the worker writes and the orchestrator reads the very same words.
#include <array>
#include <optional>
#include <ostream>
#include <string>
#include <string_view>

namespace jamlab::contract {

template <class E>
struct EnumName {
  E value;
  const char* name;
};

template <class E, std::size_t K>
constexpr const char* name_in(const std::array<EnumName<E>, K>& table, E e) {
  for (const auto& n : table)
    if (n.value == e) return n.name;
  return "?";
}

template <class E, std::size_t K>
std::optional<E> parse_in(const std::array<EnumName<E>, K>& table, std::string_view s) {
  for (const auto& n : table)
    if (s == n.name) return n.value;
  return std::nullopt;
}

// "a, b, c": for the error that names what was expected.
template <class E, std::size_t K>
std::string names_in(const std::array<EnumName<E>, K>& table) {
  std::string s;
  for (const auto& n : table) s += (s.empty() ? "" : ", ") + std::string(n.name);
  return s;
}

}  // namespace jamlab::contract
