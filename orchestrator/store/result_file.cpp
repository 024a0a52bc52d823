#include "store/result_file.hpp"

#include <fmt/format.h>

#include <fstream>
#include <set>
#include <sstream>

namespace jamlab::orch {

std::variant<ResultFile, ResultProblem> parse_result_text(const std::string& text) {
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {
    // Not only parse_error: a number beyond double range (1e999) throws out_of_range, which
    // used to escape and stop jamlab at every restart on the same file.
    return ResultProblem{fmt::format("does not parse: {}", e.what())};
  }
  if (!j.is_object()) return ResultProblem{"not a JSON object"};
  static const std::set<std::string> statuses = {"converged", "not_converged", "unstable", "error",
                                                 "yielded"};
  if (!j.contains("status") || !j["status"].is_string() ||
      !statuses.count(j["status"].get<std::string>()))
    return ResultProblem{
        fmt::format("status: {}: expected one of converged, not_converged, "
                    "unstable, error, yielded",
                    j.contains("status") ? j["status"].dump() : "missing")};
  // A truncated or garbled number would otherwise land in the results table as NULL or 0.
  for (const char* k : {"phi", "pressure", "z", "floater_fraction", "steps", "wall_time", "box"})
    if (j.contains(k) && !j[k].is_null() && !j[k].is_number())
      return ResultProblem{fmt::format("{}: {}: expected a number", k, j[k].dump())};
  std::string status = j["status"];
  if ((status == "converged" || status == "not_converged") &&
      (!j.contains("phi") || !j["phi"].is_number()))
    return ResultProblem{fmt::format("phi: missing from a {} result", status)};
  if (j.contains("measurements") && !j["measurements"].is_object())
    return ResultProblem{"measurements: expected an object"};
  return ResultFile{j, status, text};
}

std::variant<ResultFile, ResultProblem> read_result_file(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) return ResultProblem{"missing"};
  std::stringstream ss;
  ss << in.rdbuf();
  return parse_result_text(ss.str());
}

}  // namespace jamlab::orch
