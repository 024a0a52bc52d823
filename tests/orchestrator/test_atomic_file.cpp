// The one atomic writer both sides use (contract/atomic_file.hpp).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "contract/atomic_file.hpp"
#include "test_support.hpp"

namespace jamlab {
namespace {

std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(AtomicFile, ReplacesTheWholeFileAndLeavesNoTemporary) {
  orch::test::TempDir dir;
  const std::string path = (dir / "result.json").string();
  contract::write_file_atomically(path, std::string_view("old"));
  contract::write_file_atomically(path, [](std::ostream& o) { o << "new " << 42; });
  EXPECT_EQ(slurp(path), "new 42");
  int entries = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir.path())) ++entries, (void)e;
  EXPECT_EQ(entries, 1);  // no .tmp left behind
}

TEST(AtomicFile, AFailureNamesTheFileAndKeepsTheOldOne) {
  orch::test::TempDir dir;
  const std::string path = (dir / "x.csv").string();
  contract::write_file_atomically(path, std::string_view("kept"));
  try {
    contract::write_file_atomically((dir / "missing" / "x.csv").string(), std::string_view("a"));
    FAIL() << "expected an error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("missing/x.csv"), std::string::npos) << e.what();
  }
  // A body that throws leaves the target as it was and no temporary behind.
  EXPECT_THROW(contract::write_file_atomically(
                   path, [](std::ostream&) { throw std::runtime_error("body failed"); }),
               std::runtime_error);
  EXPECT_EQ(slurp(path), "kept");
  int entries = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir.path())) ++entries, (void)e;
  EXPECT_EQ(entries, 1);
}

}  // namespace
}  // namespace jamlab
