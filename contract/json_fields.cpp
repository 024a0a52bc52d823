#include "contract/json_fields.hpp"

#include <sstream>

#include "contract/worker_errors.hpp"

namespace jamlab {

const nlohmann::json JsonFields::kEmpty = nlohmann::json::object();

std::string describe(const nlohmann::json& v) {
  // Invalid UTF-8 is replaced, and the cut never splits a multi-byte character, so messages
  // stay valid UTF-8 (they are written into result.json).
  std::string s = v.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
  if (s.size() > 60) {
    std::size_t cut = 57;
    while (cut > 0 && (static_cast<unsigned char>(s[cut]) & 0xC0) == 0x80) --cut;
    s = s.substr(0, cut) + "...";
  }
  return s;
}

void check_depth(const nlohmann::json& root, int max_depth, const std::string& field) {
  // Iterative: nlohmann's own copy, dump and comparison recurse and overflow the stack on
  // pathological nesting, so this runs before anything else touches the document.
  std::vector<std::pair<const nlohmann::json*, int>> todo{{&root, 0}};
  while (!todo.empty()) {
    auto [node, depth] = todo.back();
    todo.pop_back();
    if (depth > max_depth)
      throw InputError(field, "nested deeper than " + std::to_string(max_depth) + " levels");
    if (node->is_structured())
      for (const auto& child : *node) todo.push_back({&child, depth + 1});
  }
}

namespace {

std::string show(double x) {
  std::ostringstream os;
  os.precision(12);
  os << x;
  return os.str();
}

std::string show(const Range& r) {
  return std::string(r.lo_open ? "(" : "[") + (std::isinf(r.lo) ? "-inf" : show(r.lo)) + ", " +
         (std::isinf(r.hi) ? "inf" : show(r.hi)) + (r.hi_open ? ")" : "]");
}

bool inside(double x, const Range& r) {
  const bool below = r.lo_open ? !(x > r.lo) : !(x >= r.lo);
  const bool above = r.hi_open ? !(x < r.hi) : !(x <= r.hi);
  return !below && !above;
}

// 4.0 counts as 4: JSON writers differ on whether a whole number carries a point.
std::optional<long long> whole_number(const nlohmann::json& v) {
  if (v.is_number_unsigned())
    return v.get<unsigned long long>() >
                   static_cast<unsigned long long>(std::numeric_limits<long long>::max())
               ? std::nullopt
               : std::optional<long long>(v.get<long long>());
  if (v.is_number_integer()) return v.get<long long>();
  if (v.is_number_float() && std::isfinite(v.get<double>()) &&
      v.get<double>() == std::floor(v.get<double>()) && std::abs(v.get<double>()) < 9e18)
    return static_cast<long long>(v.get<double>());
  return std::nullopt;
}

}  // namespace

JsonFields::JsonFields(const nlohmann::json& obj, std::string path, std::string root_name)
    : JsonFields(obj, std::move(path), std::make_shared<std::vector<FieldProblem>>()) {
  if (!obj.is_object()) {
    problems_->push_back(
        {path_.empty() ? root_name : path_, "must be a JSON object, got " + describe(obj)});
  }
}

JsonFields::JsonFields(const nlohmann::json& obj, std::string path,
                       std::shared_ptr<std::vector<FieldProblem>> problems)
    : obj_(obj.is_object() ? obj : kEmpty),
      path_(std::move(path)),
      broken_(!obj.is_object()),
      problems_(std::move(problems)) {}

std::string JsonFields::path(const std::string& key) const {
  return field_path(path_, key);
}

void JsonFields::problem(const std::string& key, const std::string& problem) {
  problems_->push_back({path(key), problem});
}

bool JsonFields::has_problem(const std::string& key) const {
  const std::string p = path(key);
  for (const auto& q : *problems_)
    if (q.path == p || (q.path.size() > p.size() && q.path.compare(0, p.size(), p) == 0 &&
                        (q.path[p.size()] == '.' || q.path[p.size()] == '[')))
      return true;
  return false;
}

void JsonFields::problem_here(const std::string& problem) {
  problems_->push_back({path_, problem});
}

const nlohmann::json* JsonFields::find(const std::string& key) {
  read_.insert(key);
  auto it = obj_.find(key);
  if (it == obj_.end() || it->is_null()) return nullptr;
  return &*it;
}

const nlohmann::json* JsonFields::missing(const std::string& key, bool has_fallback) {
  if (!has_fallback && !broken_) problem(key, "is required");
  return nullptr;
}

const nlohmann::json& JsonFields::raw(const std::string& key) {
  const nlohmann::json* v = find(key);
  static const nlohmann::json kNull;
  return v ? *v : kNull;
}

std::optional<double> JsonFields::checked_number(const nlohmann::json& v, const std::string& at,
                                                 const Range& range) {
  std::string why;
  if (!v.is_number())
    why = "must be a number, got ";
  else if (!std::isfinite(v.get<double>()))
    why = "must be finite, got ";
  else if (!inside(v.get<double>(), range))
    why = "must lie in " + show(range) + ", got ";
  else
    return v.get<double>();
  problems_->push_back({at, why + describe(v)});
  return std::nullopt;
}

std::optional<double> JsonFields::maybe_number(const std::string& key, const Range& range) {
  const nlohmann::json* v = find(key);
  return v ? checked_number(*v, path(key), range) : std::nullopt;
}

double JsonFields::number(const std::string& key, std::optional<double> fallback,
                          const Range& range) {
  if (!find(key)) missing(key, fallback.has_value());
  return maybe_number(key, range)
      .value_or(fallback.value_or(std::isfinite(range.lo) ? range.lo : 0.0));
}

double JsonFields::number_or_infinity(const std::string& key, std::optional<double> fallback,
                                      double lo) {
  const nlohmann::json* v = find(key);
  if (v && v->is_string()) {
    if (v->get<std::string>() == "infinity") return std::numeric_limits<double>::infinity();
    problem(key, "must be a number or \"infinity\", got " + describe(*v));
    return fallback.value_or(lo);
  }
  return number(key, fallback, Range{lo, std::numeric_limits<double>::infinity(), false, true});
}

std::optional<long long> JsonFields::maybe_integer(const std::string& key, long long lo,
                                                   long long hi) {
  const nlohmann::json* v = find(key);
  if (!v) return std::nullopt;
  const std::string range =
      "[" + std::to_string(lo) + ", " +
      (hi == std::numeric_limits<long long>::max() ? "inf)" : std::to_string(hi) + "]");
  if (!v->is_number()) {
    problem(key, "must be an integer, got " + describe(*v));
    return std::nullopt;
  }
  const std::optional<long long> x = whole_number(*v);
  if (!x && !v->is_number_unsigned()) {
    problem(key, "must be an integer, got " + describe(*v));
    return std::nullopt;
  }
  if (!x || *x < lo || *x > hi) {
    problem(key, "must lie in " + range + ", got " + describe(*v));
    return std::nullopt;
  }
  return x;
}

long long JsonFields::integer(const std::string& key, std::optional<long long> fallback,
                              long long lo, long long hi) {
  if (!find(key)) missing(key, fallback.has_value());
  return maybe_integer(key, lo, hi).value_or(fallback.value_or(lo));
}

bool JsonFields::boolean(const std::string& key, std::optional<bool> fallback) {
  const nlohmann::json* v = find(key);
  if (!v) {
    missing(key, fallback.has_value());
    return fallback.value_or(false);
  }
  if (!v->is_boolean()) {
    problem(key, "must be true or false, got " + describe(*v));
    return fallback.value_or(false);
  }
  return v->get<bool>();
}

std::optional<std::string> JsonFields::maybe_text(const std::string& key) {
  const nlohmann::json* v = find(key);
  if (!v) return std::nullopt;
  if (!v->is_string()) {
    problem(key, "must be a string, got " + describe(*v));
    return std::nullopt;
  }
  return v->get<std::string>();
}

std::string JsonFields::text(const std::string& key, std::optional<std::string> fallback) {
  if (!find(key)) missing(key, fallback.has_value());
  return maybe_text(key).value_or(fallback.value_or(""));
}

std::string JsonFields::choice(const std::string& key, std::optional<std::string> fallback,
                               const std::vector<std::string>& allowed) {
  const bool present = find(key) != nullptr;
  const std::optional<std::string> s = maybe_text(key);
  if (!present) missing(key, fallback.has_value());
  if (!s) return fallback.value_or(allowed.front());
  for (const auto& a : allowed)
    if (a == *s) return *s;
  std::string list;
  for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
  problem(key, "must be one of " + list + ", got " + describe(*s));
  return fallback.value_or(allowed.front());
}

std::vector<double> JsonFields::number_list(const std::string& key, const Range& range) {
  const nlohmann::json* v = find(key);
  std::vector<double> out;
  if (!v) return out;
  if (!v->is_array()) {
    problem(key, "must be a list of numbers, got " + describe(*v));
    return out;
  }
  for (std::size_t k = 0; k < v->size(); ++k) {
    const std::string at = path(key) + "[" + std::to_string(k) + "]";
    if ((*v)[k].is_null()) {  // inside a list, null leaves a hole rather than a default
      problems_->push_back({at, "must be a number"});
    } else if (const auto x = checked_number((*v)[k], at, range)) {
      out.push_back(*x);
    }
  }
  return out;
}

std::vector<std::string> JsonFields::text_list(const std::string& key) {
  const nlohmann::json* v = find(key);
  std::vector<std::string> out;
  if (!v) return out;
  if (!v->is_array()) {
    problem(key, "must be a list of strings, got " + describe(*v));
    return out;
  }
  for (std::size_t k = 0; k < v->size(); ++k) {
    if ((*v)[k].is_string())
      out.push_back((*v)[k].get<std::string>());
    else
      problems_->push_back({path(key) + "[" + std::to_string(k) + "]",
                            "must be a string, got " + describe((*v)[k])});
  }
  return out;
}

JsonFields JsonFields::object(const std::string& key) {
  const nlohmann::json* v = find(key);
  if (v && !v->is_object()) problem(key, "must be a JSON object, got " + describe(*v));
  return JsonFields(v ? *v : kEmpty, path(key), problems_);
}

std::vector<JsonFields> JsonFields::object_list(const std::string& key) {
  const nlohmann::json* v = find(key);
  std::vector<JsonFields> out;
  if (!v) return out;
  if (!v->is_array()) {
    problem(key, "must be a list of objects, got " + describe(*v));
    return out;
  }
  for (std::size_t k = 0; k < v->size(); ++k) {
    const std::string p = path(key) + "[" + std::to_string(k) + "]";
    if (!(*v)[k].is_object())
      problems_->push_back({p, "must be a JSON object, got " + describe((*v)[k])});
    else
      out.push_back(JsonFields((*v)[k], p, problems_));
  }
  return out;
}

void JsonFields::finish() {
  std::string known;
  for (const auto& k : read_) known += (known.empty() ? "" : ", ") + k;
  for (auto it = obj_.begin(); it != obj_.end(); ++it)
    if (!read_.count(it.key()))
      problem(it.key(), "unknown field (value " + describe(it.value()) +
                            (known.empty() ? "" : "; known here: " + known) + ")");
}

std::vector<std::string> JsonFields::messages() const {
  std::vector<std::string> out;
  for (const auto& p : *problems_) out.push_back(p.path + ": " + p.problem);
  return out;
}

void JsonFields::throw_if_failed() const {
  if (problems_->empty()) return;
  std::string rest;
  for (std::size_t i = 1; i < problems_->size(); ++i)
    rest += "; " + (*problems_)[i].path + ": " + (*problems_)[i].problem;
  throw InputError(problems_->front().path, problems_->front().problem + rest);
}

}  // namespace jamlab
