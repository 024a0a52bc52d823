// The words and columns both sides of the worker contract share (contract/): each enum's
// names read back as the same value, the exit codes invert, every result field has its
// column in the migrated schema, and validation names the field it refuses.
#include <gtest/gtest.h>

#include <set>

#include "contract/classification.hpp"
#include "contract/exit_code.hpp"
#include "contract/relax_method.hpp"
#include "contract/result_columns.hpp"
#include "contract/start_kind.hpp"
#include "contract/unstable_cause.hpp"
#include "contract/worker_result.hpp"
#include "db/db.hpp"
#include "db/migrations.hpp"

namespace jamlab::contract {
namespace {

template <class E, std::size_t K>
void expect_round_trip(const std::array<EnumName<E>, K>& table) {
  std::set<std::string> seen;
  for (const auto& n : table) {
    EXPECT_TRUE(seen.insert(n.name).second) << "name twice: " << n.name;
    EXPECT_EQ(parse_in(table, n.name), n.value) << n.name;
    EXPECT_STREQ(name_in(table, n.value), n.name);
  }
  EXPECT_FALSE(parse_in(table, "Converged").has_value());  // exact spelling only
  EXPECT_FALSE(parse_in(table, "").has_value());
}

TEST(Contract, EveryEnumNameReadsBackAsItsValue) {
  expect_round_trip(kResultStatusNames);
  expect_round_trip(kClassificationNames);
  expect_round_trip(kUnstableCauseNames);
  expect_round_trip(kRelaxMethodNames);
  expect_round_trip(kStartKindNames);
}

TEST(Contract, ExitCodesInvert) {
  for (ExitCode e : {ExitCode::ok, ExitCode::bad_input, ExitCode::unstable, ExitCode::internal,
                     ExitCode::yielded})
    EXPECT_EQ(exit_code_of(code(e)), e);
  for (int other : {1, 6, 127, 137, -1}) EXPECT_FALSE(exit_code_of(other).has_value()) << other;
}

TEST(Contract, EveryResultFieldHasItsColumnInTheSchema) {
  orch::Db db(":memory:");
  orch::migrate(db);
  std::set<std::string> columns;
  orch::Statement q(db, "SELECT name FROM pragma_table_info('results')");
  while (q.step()) columns.insert(q.text(0));
  ASSERT_FALSE(columns.empty());
  std::set<std::string> fields;
  for (const auto& c : kResultColumns) {
    EXPECT_TRUE(columns.count(c.column)) << c.field << " -> results." << c.column;
    EXPECT_TRUE(fields.insert(c.field).second) << "field twice: " << c.field;
  }
}

TEST(Contract, ValidationNamesTheFieldItRefuses) {
  auto problem = [](const std::string& text) {
    auto r = parse_worker_result(text);
    return std::holds_alternative<ResultProblem>(r) ? std::get<ResultProblem>(r).what : "";
  };
  EXPECT_EQ(problem(R"({"status": "converged", "phi": 0.6, "contacts": "12"})"),
            R"(contacts: must be a number, got "12")");
  EXPECT_EQ(problem(R"({"status": "converged", "phi": 0.6, "message": 3})"),
            "message: must be a string, got 3");
  EXPECT_EQ(problem(R"({"status": "converged", "phi": 0.6, "classification": "stuck"})"),
            R"(classification: must be one of jammed, unjammed, got "stuck")");
  EXPECT_EQ(
      problem(R"({"status": "done"})"),
      R"(status: must be one of converged, not_converged, unstable, error, yielded, got "done")");
  EXPECT_EQ(problem(R"({"status": "not_converged"})"),
            "phi: is required in a not_converged result");
  EXPECT_EQ(
      problem(R"({"status": "unstable", "unstable_cause": "gremlins"})"),
      R"(unstable_cause: must be one of time_step, overlap, runaway, non_finite, got "gremlins")");
  auto ok =
      parse_worker_result(R"({"status": "converged", "phi": 0.6, "classification": "jammed"})");
  ASSERT_TRUE(std::holds_alternative<WorkerResult>(ok));
  EXPECT_EQ(std::get<WorkerResult>(ok).status, ResultStatus::converged);
  EXPECT_EQ(std::get<WorkerResult>(ok).classification, Classification::jammed);
}

TEST(Contract, TheWriterRefusesWhatTheReaderWouldRefuse) {
  const auto dir = std::filesystem::temp_directory_path() / "jamlab-contract-writer";
  std::filesystem::create_directories(dir);
  std::filesystem::remove(dir / "result.json");
  EXPECT_THROW(write_worker_result(dir, {{"status", "converged"}}), std::logic_error);
  EXPECT_FALSE(std::filesystem::exists(dir / "result.json"));  // nothing half-valid is left
  write_worker_result(dir, {{"status", "converged"}, {"phi", 0.6}});
  auto back = read_worker_result(dir / "result.json");
  ASSERT_TRUE(std::holds_alternative<WorkerResult>(back));
  EXPECT_EQ(std::get<WorkerResult>(back).json["phi"], 0.6);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace jamlab::contract
