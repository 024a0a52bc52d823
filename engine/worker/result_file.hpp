#pragma once
// result.json: the job echoed back with every scalar a study needs, and the measurements.
// contract::write_worker_result validates and writes it.
#include <nlohmann/json.hpp>
#include <string>

#include "core/job.hpp"
#include "core/run_job.hpp"

namespace jamlab {

nlohmann::json result_json(const JobSpec& job, const RunOutcome& out,
                           const nlohmann::json& measurements);
nlohmann::json error_json(const nlohmann::json& job, const std::string& message,
                          const std::string& field);

}  // namespace jamlab
