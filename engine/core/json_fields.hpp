#pragma once
// Strict reading of one JSON object: every field is typed and range-checked, every error names
// its JSON path and the offending value, and finish() rejects keys nobody asked for.
#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "contract/enum_names.hpp"
#include "contract/worker_errors.hpp"

namespace jamlab {

class JsonFields {
 public:
  JsonFields(const nlohmann::json& obj, std::string path);

  bool has(const std::string& key) const { return obj_.contains(key); }
  std::string path(const std::string& key) const;
  const nlohmann::json& raw(const std::string& key);  // marks the key as read

  // A finite number in [lo, hi] (bounds exclusive where asked).
  double number(const std::string& key, std::optional<double> fallback, double lo, double hi,
                bool lo_open = false, bool hi_open = false);
  // A number, or the string "infinity" for +inf.
  double number_or_infinity(const std::string& key, std::optional<double> fallback, double lo);
  long long integer(const std::string& key, std::optional<long long> fallback, long long lo,
                    long long hi);
  bool boolean(const std::string& key, std::optional<bool> fallback);
  std::string choice(const std::string& key, std::optional<std::string> fallback,
                     const std::vector<std::string>& allowed);
  // One of a contract enum's names, read as the enum.
  template <class E, std::size_t K>
  E enum_choice(const std::string& key, E fallback,
                const std::array<contract::EnumName<E>, K>& names) {
    std::vector<std::string> allowed;
    for (const auto& n : names) allowed.push_back(n.name);
    return *contract::parse_in(names, choice(key, contract::name_in(names, fallback), allowed));
  }
  std::string text(const std::string& key, std::optional<std::string> fallback);
  std::vector<double> number_list(const std::string& key, double lo, double hi, bool lo_open,
                                  bool hi_open);
  JsonFields object(const std::string& key);  // {} when absent

  void finish() const;  // throws on the first key that no getter read

 private:
  [[noreturn]] void fail(const std::string& key, const std::string& problem) const;
  const nlohmann::json* find(const std::string& key);

  const nlohmann::json& obj_;
  std::string path_;
  std::set<std::string> read_;
  static const nlohmann::json kEmpty;
};

std::string describe(const nlohmann::json& v);  // the value as the user wrote it, shortened

// Refuses documents nested deeper than max_depth (InputError on `field`), without recursion.
void check_depth(const nlohmann::json& root, int max_depth, const std::string& field);

}  // namespace jamlab
