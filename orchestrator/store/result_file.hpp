#pragma once
// result.json as the worker writes it (docs/worker-contract.md). A file that does not parse or
// lacks a valid status is treated as absent: it is never ingested.
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <variant>

namespace jamlab::orch {

struct ResultFile {
  nlohmann::json json;
  std::string status;  // converged, not_converged, unstable, error
  std::string text;    // the file's bytes
};

struct ResultProblem {
  std::string what;  // "missing", or why it is corrupt
};

// The parsed file, or why there is none.
std::variant<ResultFile, ResultProblem> read_result_file(const std::filesystem::path& file);
std::variant<ResultFile, ResultProblem> parse_result_text(const std::string& text);

}  // namespace jamlab::orch
