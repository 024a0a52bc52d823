#pragma once
// Turns a study's base job and one combination of overrides into concrete job specs.
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "store/study_records.hpp"
#include "study/study.hpp"

namespace jamlab::orch {

// The seed comes from the study seed and the hash of the history (the job without phi and
// seed): every phi of one history starts from the same initial configuration, and a resumed
// study draws the same seeds. An explicit scene.seed (base or overrides) wins.
HistorySpec make_history(const Study& study, const nlohmann::json& overrides, int replica = 0);

nlohmann::json job_at_phi(const nlohmann::json& history_spec, double phi);

// A bisection probe's history: with the stage's stop_when_certain its relaxation stops once the
// answer is certain. Scaling jobs keep the history as stored: their pressure and Z are
// measurements, not answers.
nlohmann::json probe_history(const Stage& stage, nlohmann::json history_spec);

}  // namespace jamlab::orch
