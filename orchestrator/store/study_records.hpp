#pragma once
// What the database keeps of a study, a stage and a history: plain data, so that the store
// need not know how a study file is read (study/ makes these from a parsed Study).
#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

namespace jamlab::orch {

struct StudyRecord {
  std::string name;
  std::string content_hash;  // canonical hash of spec
  nlohmann::json spec;       // the whole study as written
  std::int64_t seed = 0;
};

struct StageRecord {
  int index = 0;
  std::string name;
  std::string kind;     // grid | bisection | scaling
  nlohmann::json spec;  // the stage's JSON as written
};

struct HistorySpec {
  nlohmann::json spec;  // full job without protocol.phi, scene.seed filled in
  std::string hash;     // canonical hash of spec
  std::string label;    // "friction=0.3 rate=200"
  nlohmann::json overrides = nlohmann::json::object();  // the non-phi overrides
  std::optional<double> phi;  // protocol.phi from base or overrides, if any
};

}  // namespace jamlab::orch
