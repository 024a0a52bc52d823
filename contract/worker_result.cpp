#include "contract/worker_result.hpp"

#include <fstream>
#include <sstream>
#include <stdexcept>

#include "contract/atomic_file.hpp"
#include "contract/result_columns.hpp"

namespace jamlab::contract {
namespace {

const char* type_name(ColumnType t) {
  switch (t) {
    case ColumnType::text:
      return "a string";
    case ColumnType::real:
      return "a number";
    case ColumnType::integer:
      return "a number";
  }
  return "?";
}

bool has_type(const nlohmann::json& v, ColumnType t) {
  if (v.is_null()) return true;
  return t == ColumnType::text ? v.is_string() : v.is_number();
}

std::string dump_of(const nlohmann::json& j, const char* key) {
  return j.contains(key) ? j[key].dump() : "missing";
}

}  // namespace

std::string WorkerResult::message() const {
  return json.contains("message") && json["message"].is_string()
             ? json["message"].get<std::string>()
             : "";
}

std::variant<WorkerResult, ResultProblem> parse_worker_result(const std::string& text) {
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {
    // Not only parse_error: a number beyond double range (1e999) throws out_of_range, which
    // used to escape and stop jamlab at every restart on the same file.
    return ResultProblem{std::string("does not parse: ") + e.what()};
  }
  if (!j.is_object()) return ResultProblem{"not a JSON object"};
  WorkerResult r;
  auto status = j.contains("status") && j["status"].is_string()
                    ? parse_result_status(j["status"].get<std::string>())
                    : std::nullopt;
  if (!status)
    return ResultProblem{"status: " + dump_of(j, "status") + ": expected one of " +
                         names_in(kResultStatusNames)};
  r.status = *status;
  // A truncated or garbled value would otherwise land in the results table as NULL or 0.
  for (const auto& c : kResultColumns)
    if (j.contains(c.field) && !has_type(j[c.field], c.type))
      return ResultProblem{std::string(c.field) + ": " + j[c.field].dump() + ": expected " +
                           type_name(c.type)};
  if (j.contains("classification") && j["classification"].is_string()) {
    r.classification = parse_classification(j["classification"].get<std::string>());
    if (!r.classification)
      return ResultProblem{"classification: " + j["classification"].dump() + ": expected one of " +
                           names_in(kClassificationNames) + " or null"};
  }
  if (holds_packing(r.status) && (!j.contains("phi") || !j["phi"].is_number()))
    return ResultProblem{std::string("phi: missing from a ") + name(r.status) + " result"};
  if (j.contains("measurements") && !j["measurements"].is_object())
    return ResultProblem{"measurements: expected an object"};
  r.json = std::move(j);
  r.text = text;
  return r;
}

std::variant<WorkerResult, ResultProblem> read_worker_result(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) return ResultProblem{"missing"};
  std::stringstream ss;
  ss << in.rdbuf();
  return parse_worker_result(ss.str());
}

void write_worker_result(const std::filesystem::path& dir, const nlohmann::json& result) {
  const std::string text =
      result.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) + "\n";
  const auto checked = parse_worker_result(text);
  if (const auto* p = std::get_if<ResultProblem>(&checked))
    throw std::logic_error("result.json would not validate: " + p->what);
  write_file_atomically((dir / "result.json").string(), text);
}

}  // namespace jamlab::contract
