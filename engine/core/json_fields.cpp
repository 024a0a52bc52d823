#include "core/json_fields.hpp"

#include <sstream>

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

std::string JsonFields::path(const std::string& key) const {
  return field_path(path_, key);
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

JsonFields::JsonFields(const nlohmann::json& obj, std::string path)
    : obj_(obj), path_(std::move(path)) {
  if (!obj_.is_object())
    throw InputError(path_.empty() ? "job" : path_, "must be a JSON object, got " + describe(obj_));
}

void JsonFields::fail(const std::string& key, const std::string& problem) const {
  throw InputError(path(key), problem);
}

const nlohmann::json* JsonFields::find(const std::string& key) {
  read_.insert(key);
  auto it = obj_.find(key);
  if (it == obj_.end() || it->is_null()) return nullptr;
  return &*it;
}

const nlohmann::json& JsonFields::raw(const std::string& key) {
  const nlohmann::json* v = find(key);
  return v ? *v : kEmpty;
}

static std::string fmt(double x) {
  std::ostringstream os;
  os.precision(12);
  os << x;
  return os.str();
}

double JsonFields::number(const std::string& key, std::optional<double> fallback, double lo,
                          double hi, bool lo_open, bool hi_open) {
  const nlohmann::json* v = find(key);
  if (!v) {
    if (fallback) return *fallback;
    fail(key, "is required");
  }
  if (!v->is_number()) fail(key, "must be a number, got " + describe(*v));
  const double x = v->get<double>();
  if (!std::isfinite(x)) fail(key, "must be finite, got " + describe(*v));
  const bool below = lo_open ? !(x > lo) : !(x >= lo);
  const bool above = hi_open ? !(x < hi) : !(x <= hi);
  if (below || above) {
    const std::string range = std::string(lo_open ? "(" : "[") + fmt(lo) + ", " +
                              (std::isinf(hi) ? "inf" : fmt(hi)) + (hi_open ? ")" : "]");
    fail(key, "must lie in " + range + ", got " + describe(*v));
  }
  return x;
}

double JsonFields::number_or_infinity(const std::string& key, std::optional<double> fallback,
                                      double lo) {
  const nlohmann::json* v = find(key);
  if (v && v->is_string()) {
    if (v->get<std::string>() == "infinity") return std::numeric_limits<double>::infinity();
    fail(key, "must be a number or \"infinity\", got " + describe(*v));
  }
  read_.erase(key);
  return number(key, fallback, lo, std::numeric_limits<double>::infinity(), false, true);
}

long long JsonFields::integer(const std::string& key, std::optional<long long> fallback,
                              long long lo, long long hi) {
  const nlohmann::json* v = find(key);
  if (!v) {
    if (fallback) return *fallback;
    fail(key, "is required");
  }
  long long x = 0;
  if (v->is_number_integer()) {
    if (v->is_number_unsigned() &&
        v->get<unsigned long long>() >
            static_cast<unsigned long long>(std::numeric_limits<long long>::max()))
      fail(key, "must lie in [" + std::to_string(lo) + ", " + std::to_string(hi) + "], got " +
                    describe(*v));
    x = v->get<long long>();
  } else if (v->is_number_float() && std::isfinite(v->get<double>()) &&
             v->get<double>() == std::floor(v->get<double>()) &&
             std::abs(v->get<double>()) < 9e18) {
    x = static_cast<long long>(v->get<double>());  // 4.0 counts as 4
  } else {
    fail(key, "must be an integer, got " + describe(*v));
  }
  if (x < lo || x > hi)
    fail(key, "must lie in [" + std::to_string(lo) + ", " + std::to_string(hi) + "], got " +
                  describe(*v));
  return x;
}

bool JsonFields::boolean(const std::string& key, std::optional<bool> fallback) {
  const nlohmann::json* v = find(key);
  if (!v) {
    if (fallback) return *fallback;
    fail(key, "is required");
  }
  if (!v->is_boolean()) fail(key, "must be true or false, got " + describe(*v));
  return v->get<bool>();
}

std::string JsonFields::text(const std::string& key, std::optional<std::string> fallback) {
  const nlohmann::json* v = find(key);
  if (!v) {
    if (fallback) return *fallback;
    fail(key, "is required");
  }
  if (!v->is_string()) fail(key, "must be a string, got " + describe(*v));
  return v->get<std::string>();
}

std::string JsonFields::choice(const std::string& key, std::optional<std::string> fallback,
                               const std::vector<std::string>& allowed) {
  const std::string s = text(key, fallback);
  for (const auto& a : allowed)
    if (a == s) return s;
  std::string list;
  for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
  fail(key, "must be one of " + list + ", got \"" + s + "\"");
}

std::vector<double> JsonFields::number_list(const std::string& key, double lo, double hi,
                                            bool lo_open, bool hi_open) {
  const nlohmann::json* v = find(key);
  std::vector<double> out;
  if (!v) return out;
  if (!v->is_array()) fail(key, "must be a list of numbers, got " + describe(*v));
  for (std::size_t k = 0; k < v->size(); ++k) {
    nlohmann::json wrap = {{"v", (*v)[k]}};
    JsonFields item(wrap, path(key) + "[" + std::to_string(k) + "]");
    try {
      out.push_back(item.number("v", std::nullopt, lo, hi, lo_open, hi_open));
    } catch (const InputError& e) {
      const std::string msg = e.what();
      throw InputError(path(key) + "[" + std::to_string(k) + "]", msg.substr(msg.find(": ") + 2));
    }
  }
  return out;
}

JsonFields JsonFields::object(const std::string& key) {
  const nlohmann::json* v = find(key);
  if (!v) return JsonFields(kEmpty, path(key));
  if (!v->is_object()) fail(key, "must be a JSON object, got " + describe(*v));
  return JsonFields(*v, path(key));
}

void JsonFields::finish() const {
  for (auto it = obj_.begin(); it != obj_.end(); ++it)
    if (!read_.count(it.key()))
      throw InputError(path(it.key()), "unknown field (value " + describe(it.value()) + ")");
}

}  // namespace jamlab
