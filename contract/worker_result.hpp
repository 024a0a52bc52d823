#pragma once
// result.json (docs/worker-contract.md): the worker writes it last and atomically, so its
// presence means the run is over; the orchestrator ingests only a file that validates. Both
// sides go through here, so that the worker can never write a file the orchestrator refuses.
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <variant>

#include "contract/classification.hpp"
#include "contract/result_status.hpp"

namespace jamlab::contract {

struct WorkerResult {
  nlohmann::json json;
  ResultStatus status = ResultStatus::error;
  std::optional<Classification> classification;
  std::string text;  // the file's bytes, stored verbatim as results.raw

  // The message, or "" when there is none.
  std::string message() const;
};

struct ResultProblem {
  std::string what;  // "missing", or why the file is corrupt, naming the field
};

// Every field of kResultColumns has its column's type (or is null), status, classification
// and unstable_cause are words of the contract, and a result holding a packing has its phi.
std::variant<WorkerResult, ResultProblem> parse_worker_result(const std::string& text);
std::variant<WorkerResult, ResultProblem> read_worker_result(const std::filesystem::path& file);

// Validates `result` and writes it to dir/result.json atomically (contract/atomic_file.hpp).
// Throws std::logic_error naming the field when it would not validate: that is a worker bug.
void write_worker_result(const std::filesystem::path& dir, const nlohmann::json& result);

}  // namespace jamlab::contract
