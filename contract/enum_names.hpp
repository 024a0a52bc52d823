#pragma once
// The spelling of each contract enum in job.json and result.json: one table per enum, so that
// the worker writes and the orchestrator reads the very same words.
#include <array>
#include <optional>
#include <ostream>
#include <string>
#include <string_view>
#include <vector>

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

// The names in table order, for a reader that offers them as choices.
template <class E, std::size_t K>
std::vector<std::string> names_of(const std::array<EnumName<E>, K>& table) {
  std::vector<std::string> out;
  for (const auto& n : table) out.emplace_back(n.name);
  return out;
}

}  // namespace jamlab::contract
