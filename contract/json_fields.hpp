#pragma once
// The one strict reader of JSON input, used for job.json, its measure block and study files.
// Every field is typed and range-checked; every problem names its JSON path and the value as
// the user wrote it; and every problem of a document is collected, so that a user fixes them
// all in one edit instead of meeting them one run at a time. A view on a nested object shares
// the problem list of the document it came from.
#include <array>
#include <limits>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "contract/enum_names.hpp"

namespace jamlab {

struct FieldProblem {
  std::string path;     // JSON path, "scene.radius" or "stages[1].lo"
  std::string problem;  // what is wrong, with the value as written
};

// A closed or open interval for a number; the message shows it as "[0, inf)".
struct Range {
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  bool lo_open = false;
  bool hi_open = false;
  static Range positive() { return {0, std::numeric_limits<double>::infinity(), true, true}; }
  static Range at_least(double lo) { return {lo, std::numeric_limits<double>::infinity()}; }
};

class JsonFields {
 public:
  // A view on the document `obj`, whose own path is `path` ("" for the root). A value that is
  // not an object is a problem at `path` (or at `root_name` for the root).
  explicit JsonFields(const nlohmann::json& obj, std::string path = "",
                      std::string root_name = "job");

  // Whether the key is present; asking makes it a field this object knows.
  bool has(const std::string& key) {
    read_.insert(key);
    return obj_.contains(key);
  }
  std::string path(const std::string& key) const;
  const nlohmann::json& value() const { return obj_; }  // the object itself ({} when broken)
  const nlohmann::json& raw(const std::string& key);    // marks the key as read; null when absent

  // Each getter returns the value, or on a problem records it and returns the fallback (or a
  // neutral value when there is none), so that parsing goes on to find the next problem. An
  // absent or null key takes the fallback; without one it is a problem ("is required").
  double number(const std::string& key, std::optional<double> fallback, const Range& range);
  double number(const std::string& key, std::optional<double> fallback, double lo, double hi,
                bool lo_open = false, bool hi_open = false) {
    return number(key, fallback, Range{lo, hi, lo_open, hi_open});
  }
  // A number, or the string "infinity" for +inf.
  double number_or_infinity(const std::string& key, std::optional<double> fallback, double lo);
  long long integer(const std::string& key, std::optional<long long> fallback, long long lo,
                    long long hi);
  bool boolean(const std::string& key, std::optional<bool> fallback);
  std::string text(const std::string& key, std::optional<std::string> fallback);
  std::string choice(const std::string& key, std::optional<std::string> fallback,
                     const std::vector<std::string>& allowed);
  // One of a contract enum's names, read as the enum.
  template <class E, std::size_t K>
  E enum_choice(const std::string& key, E fallback,
                const std::array<contract::EnumName<E>, K>& names) {
    const auto parsed = contract::parse_in(
        names, choice(key, contract::name_in(names, fallback), contract::names_of(names)));
    return parsed ? *parsed : fallback;
  }

  // The same, with nothing for an absent or null key and for a value with a problem.
  std::optional<double> maybe_number(const std::string& key, const Range& range);
  std::optional<long long> maybe_integer(const std::string& key, long long lo, long long hi);
  std::optional<std::string> maybe_text(const std::string& key);

  std::vector<double> number_list(const std::string& key, const Range& range);
  std::vector<double> number_list(const std::string& key, double lo, double hi, bool lo_open,
                                  bool hi_open) {
    return number_list(key, Range{lo, hi, lo_open, hi_open});
  }
  std::vector<std::string> text_list(const std::string& key);
  JsonFields object(const std::string& key);  // an empty view when absent
  // The objects of an array, each a view with its path "key[i]".
  std::vector<JsonFields> object_list(const std::string& key);

  // Records a problem at `key` under this object, or at the object itself.
  void problem(const std::string& key, const std::string& problem);
  void problem_here(const std::string& problem);
  void finish();  // records every key that no getter read

  bool ok() const { return problems_->empty(); }  // no problem anywhere in the document
  // Whether `key`, or anything inside it, has a problem: a check that combines fields skips
  // those already refused instead of adding a problem that only follows from theirs.
  bool has_problem(const std::string& key) const;
  const std::vector<FieldProblem>& problems() const { return *problems_; }
  std::vector<std::string> messages() const;  // "path: problem", one per problem
  // Throws InputError at the first problem's path, its message listing every problem.
  void throw_if_failed() const;

 private:
  JsonFields(const nlohmann::json& obj, std::string path,
             std::shared_ptr<std::vector<FieldProblem>> problems);
  const nlohmann::json* find(const std::string& key);
  // v as a number in range, or a problem recorded at `at`.
  std::optional<double> checked_number(const nlohmann::json& v, const std::string& at,
                                       const Range& range);
  const nlohmann::json* missing(const std::string& key, bool has_fallback);

  const nlohmann::json& obj_;
  std::string path_;
  std::set<std::string> read_;
  bool broken_ = false;  // the value was not an object; its missing keys are not news
  std::shared_ptr<std::vector<FieldProblem>> problems_;
  static const nlohmann::json kEmpty;
};

std::string describe(const nlohmann::json& v);  // the value as the user wrote it, shortened

// Refuses documents nested deeper than max_depth (InputError on `field`), without recursion.
void check_depth(const nlohmann::json& root, int max_depth, const std::string& field);

}  // namespace jamlab
