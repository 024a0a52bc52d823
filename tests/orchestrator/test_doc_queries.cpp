// Every example query of docs/orchestrator.md, run on a small real study: each must run and
// return rows, so that the documentation cannot promise what the views do not hold.
#include <gtest/gtest.h>

#include <fstream>
#include <regex>
#include <sstream>

#include "db/db.hpp"
#include "support/child_process.hpp"
#include "test_support.hpp"

namespace jamlab::orch {
namespace {

using test::slurp;
using test::TempDir;
namespace fs = std::filesystem;

// A bisection with its scaling stage, and a grid job that ends unstable (failed).
const char* kStudy = R"({
  "name": "docs", "seed": 2,
  "base": {"scene": {"n": 64, "material": "silicone_droplets"},
           "protocol": {"rate": 0.015, "relax": {"window": 2000, "max_steps": 20000}}},
  "stages": [
    {"name": "phi_c", "kind": "bisection", "lo": 0.58, "hi": 0.70, "tolerance": 0.03,
     "max_probes": 5},
    {"name": "scaling", "kind": "scaling", "bisection": "phi_c", "dphi": [0.005, 0.01, 0.02],
     "min_points": 3},
    {"name": "broken", "kind": "grid", "axes": {"protocol.phi": [0.7], "protocol.dt_fraction": [4]}}
  ]})";

// The statements of the ```sql block after "Example queries" in docs/orchestrator.md.
std::vector<std::string> documented_queries() {
  const std::string doc = slurp(test::source_dir() / "docs/orchestrator.md");
  const auto at = doc.find("Example queries");
  const auto begin = doc.find("```sql\n", at);
  const auto end = doc.find("```", begin + 7);
  if (at == std::string::npos || begin == std::string::npos || end == std::string::npos) return {};
  std::string block = doc.substr(begin + 7, end - begin - 7);
  block = std::regex_replace(block, std::regex("--[^\n]*"), "");
  std::vector<std::string> out;
  std::size_t start = 0;
  for (std::size_t semi; (semi = block.find(';', start)) != std::string::npos; start = semi + 1) {
    std::string q = block.substr(start, semi - start);
    if (q.find_first_not_of(" \n\t") != std::string::npos) out.push_back(q);
  }
  return out;
}

// The `sqlite3 DB 'query'` lines of the README.
std::vector<std::string> readme_queries() {
  std::istringstream in(slurp(test::source_dir() / "README.md"));
  std::vector<std::string> out;
  const std::regex line(R"(^sqlite3 \S+ '([^']+)'\s*$)");
  std::smatch m;
  for (std::string l; std::getline(in, l);)
    if (std::regex_match(l, m, line)) out.push_back(m[1]);
  return out;
}

TEST(DocQueries, EveryExampleQueryRunsAndReturnsRows) {
  if (!fs::exists(test::bin_dir() / "jamlab-worker")) GTEST_SKIP() << "needs jamlab-worker";
  auto queries = documented_queries();
  ASSERT_GE(queries.size(), 8u) << "the example block of docs/orchestrator.md was not found";
  const auto readme = readme_queries();
  ASSERT_GE(readme.size(), 3u) << "the README's sqlite3 lines were not found";
  queries.insert(queries.end(), readme.begin(), readme.end());
  TempDir dir;
  std::ofstream(dir / "docs.json") << kStudy;
  const int rc = ::jamlab::test::run(
      {(test::bin_dir() / "jamlab").string(), "run", (dir / "docs.json").string(), "--db",
       (dir / "d.db").string(), "--jobs", "2"},
      dir / "log");
  ASSERT_EQ(rc, 4) << "the study has one failing job by design\n" << slurp(dir / "log");
  Db db(dir / "d.db");
  for (const std::string& sql : queries) {
    try {
      Statement q(db, sql);
      EXPECT_TRUE(q.step()) << "no rows:" << sql;
    } catch (const std::exception& e) {
      ADD_FAILURE() << e.what() << "\n" << sql;
    }
  }
  // The effective values: the droplets' force law comes from the material, not an override.
  Statement law(db,
                "SELECT COUNT(*) FROM v_results WHERE force_law IS NULL OR radius IS NULL"
                " OR study IS NULL OR version IS NULL OR role IS NULL");
  law.step();
  EXPECT_EQ(law.int64(0), 0);
}

}  // namespace
}  // namespace jamlab::orch
