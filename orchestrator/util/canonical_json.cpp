#include "util/canonical_json.hpp"

#include <cmath>
#include <limits>

#include "util/sha256.hpp"

namespace jamlab::orch {

nlohmann::json canonicalize(const nlohmann::json& j) {
  using nlohmann::json;
  switch (j.type()) {
    case json::value_t::object: {
      json out = json::object();
      for (auto it = j.begin(); it != j.end(); ++it) out[it.key()] = canonicalize(it.value());
      return out;
    }
    case json::value_t::array: {
      json out = json::array();
      for (const auto& v : j) out.push_back(canonicalize(v));
      return out;
    }
    case json::value_t::number_unsigned:
      if (j.get<std::uint64_t>() <=
          static_cast<std::uint64_t>(std::numeric_limits<std::int64_t>::max()))
        return json(static_cast<std::int64_t>(j.get<std::uint64_t>()));
      return j;
    case json::value_t::number_float: {
      double d = j.get<double>();
      // 2^53: beyond it not every integer is a double, so keep the float spelling.
      if (std::isfinite(d) && d == std::floor(d) && std::fabs(d) < 9007199254740992.0)
        return json(static_cast<std::int64_t>(d));
      if (d == 0.0) return json(0);  // -0.0 too
      return j;
    }
    default:
      return j;
  }
}

std::string canonical_dump(const nlohmann::json& j) {
  // Invalid UTF-8 is replaced rather than thrown on; valid text dumps exactly as before, so
  // the hashes already in databases do not change.
  return canonicalize(j).dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
}

std::string canonical_hash(const nlohmann::json& j) {
  return sha256_hex(canonical_dump(j));
}

std::int64_t derive_seed(std::int64_t study_seed, const std::string& hash, int replica) {
  std::string h =
      sha256_hex(std::to_string(study_seed) + ":" + hash + ":" + std::to_string(replica));
  std::uint64_t v = std::stoull(h.substr(0, 15), nullptr, 16);
  return static_cast<std::int64_t>(v % 2147483646ULL) + 1;
}

}  // namespace jamlab::orch
