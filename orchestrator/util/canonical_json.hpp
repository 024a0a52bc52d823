#pragma once
// Job identity: the same physical job must hash the same however it was written, so keys are
// sorted (nlohmann's object is an ordered map) and integral floats become integers (4.0 == 4).
#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>

namespace jamlab::orch {

nlohmann::json canonicalize(const nlohmann::json& j);
std::string canonical_dump(const nlohmann::json& j);
// SHA-256 hex of canonical_dump.
std::string canonical_hash(const nlohmann::json& j);

// A seed in [1, 2^31 - 1] drawn from the study seed and a hash (and a replica index), so a
// resumed or re-run study draws the same seeds without storing them first.
std::int64_t derive_seed(std::int64_t study_seed, const std::string& hash, int replica = 0);

}  // namespace jamlab::orch
