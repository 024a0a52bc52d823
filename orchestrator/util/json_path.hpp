#pragma once
// Dotted job paths ("protocol.rate") and JSON paths for messages ("stages[1].lo").
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

namespace jamlab::orch {

// Sets j at a dotted path, creating objects on the way.
void set_dotted(nlohmann::json& j, const std::string& path, const nlohmann::json& value);
// The value at a dotted path, or nullopt.
std::optional<nlohmann::json> get_dotted(const nlohmann::json& j, const std::string& path);
// Removes the value at a dotted path (and nothing else).
void erase_dotted(nlohmann::json& j, const std::string& path);

// The first path at which a and b differ ("" when equal), in message syntax.
std::string first_difference(const nlohmann::json& a, const nlohmann::json& b,
                             const std::string& prefix = "");

}  // namespace jamlab::orch
