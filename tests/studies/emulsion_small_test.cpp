// The paper's emulsion study at N = 1500 (studies/zhang-makse-2005/emulsion-small.json), run
// end to end by the real binaries: phi_c must fall in the finite-size range of random close
// packing, 0.63 to 0.65, and Z_c within 0.3 of the isostatic 6, for both compression rates.
// About 20 minutes on 2 cores, so ctest label `slow`, which tools/test leaves out unless
// JAMLAB_SLOW_TESTS=1 (README, Set-up and tests). JAMLAB_STUDY_JOBS sets --jobs (default 2).
#include <fcntl.h>
#include <gtest/gtest.h>
#include <spawn.h>
#include <sys/wait.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "db/db.hpp"
#include "support/child_process.hpp"

namespace jamlab::orch {
namespace {

namespace fs = std::filesystem;
using ::jamlab::test::run;
using ::jamlab::test::spawn;
using ::jamlab::test::wait_exit;

TEST(PaperStudies, EmulsionSmallJamsAtRandomClosePackingAndIsostatic) {
  const fs::path dir =
      fs::temp_directory_path() / ("jamlab-emulsion-small-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const char* jobs = std::getenv("JAMLAB_STUDY_JOBS");
  const fs::path study =
      fs::path(JAMLAB_SOURCE_DIR) / "studies" / "zhang-makse-2005" / "emulsion-small.json";
  const int rc = run({std::string(JAMLAB_BIN_DIR) + "/jamlab", "run", study.string(), "--db",
                      (dir / "e.db").string(), "--jobs", jobs ? jobs : "2"},
                     dir / "run.log");
  ASSERT_EQ(rc, 0) << "see " << (dir / "run.log");

  Db db(dir / "e.db");
  Statement q(db,
              "SELECT t.label, t.phi_c, f.z_c, f.z_c_se, g.z_c, g.z_c_se FROM v_phi_c t"
              " JOIN fits f ON f.history_id = t.history_id AND f.mode = 'fixed'"
              " JOIN fits g ON g.history_id = t.history_id AND g.mode = 'free'"
              " WHERE t.study = 'zm2005-emulsion-small' AND f.status = 'ok' AND g.status = 'ok'");
  int histories = 0;
  while (q.step()) {
    ++histories;
    const double phi_c = q.real(1), z_fixed = q.real(2), z_free = q.real(4);
    std::printf("%s: phi_c %.4f, Z_c %.2f +- %.2f (phi_c fixed), %.2f +- %.2f (free)\n",
                q.text(0).c_str(), phi_c, z_fixed, q.real(3), z_free, q.real(5));
    EXPECT_GE(phi_c, 0.63) << q.text(0);
    EXPECT_LE(phi_c, 0.65) << q.text(0);
    EXPECT_LT(std::abs(z_fixed - 6), 0.3) << q.text(0);
    EXPECT_LT(std::abs(z_free - 6), 0.3) << q.text(0);
  }
  EXPECT_EQ(histories, 2);
  if (!::testing::Test::HasFailure()) fs::remove_all(dir);
}

}  // namespace
}  // namespace jamlab::orch
