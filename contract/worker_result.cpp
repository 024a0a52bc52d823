#include "contract/worker_result.hpp"

#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string_view>

#include "contract/atomic_file.hpp"
#include "contract/json_fields.hpp"
#include "contract/result_columns.hpp"
#include "contract/unstable_cause.hpp"

namespace jamlab::contract {
namespace {

// Reads one column's value as its type, so that a truncated or garbled value is refused here
// instead of landing in the results table as NULL or 0.
void check_column(JsonFields& f, const ResultColumn& c) {
  if (c.type == ColumnType::text)
    f.maybe_text(c.field);
  else
    f.maybe_number(c.field, Range{});
}

std::string joined(const std::vector<std::string>& problems) {
  std::string out;
  for (const auto& p : problems) out += (out.empty() ? "" : "; ") + p;
  return out;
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
  JsonFields f(j, "", "result");
  WorkerResult r;
  const std::string status = f.choice("status", std::nullopt, names_of(kResultStatusNames));
  r.status = parse_result_status(status).value_or(ResultStatus::error);
  if (!f.raw("unstable_cause").is_null())
    f.choice("unstable_cause", std::nullopt, names_of(kUnstableCauseNames));
  if (!f.raw("classification").is_null())
    r.classification = parse_classification(
        f.choice("classification", std::nullopt, names_of(kClassificationNames)));
  for (const auto& c : kResultColumns)
    if (std::string_view(c.field) != "status" && std::string_view(c.field) != "classification")
      check_column(f, c);
  if (!f.has_problem("status") && holds_packing(r.status) && f.raw("phi").is_null())
    f.problem("phi", std::string("is required in a ") + name(r.status) + " result");
  f.object("measurements");
  if (!f.ok()) return ResultProblem{joined(f.messages())};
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
