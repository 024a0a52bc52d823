// The command line as docs/orchestrator.md describes it: exit codes, global options after the
// subcommand, --version, export formats, and refusals that name what is wrong.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <chrono>
#include <fstream>
#include <nlohmann/json.hpp>
#include <thread>

#include "db/db.hpp"
#include "db/migrations.hpp"
#include "support/child_process.hpp"
#include "test_support.hpp"
#include "util/clock.hpp"

namespace jamlab::orch {
namespace {

using ::jamlab::test::run;
using test::slurp;
using test::TempDir;
namespace fs = std::filesystem;

std::string jamlab() {
  return (test::bin_dir() / "jamlab").string();
}

std::string quickstart() {
  return (test::source_dir() / "studies/quickstart.json").string();
}

TEST(Cli, CommandLineMistakesExitTwoWithTheirMessage) {
  TempDir dir;
  struct Case {
    std::vector<std::string> args;
    std::string says;
  };
  for (const Case& c :
       {Case{{jamlab()}, "subcommand is required"},
        Case{{jamlab(), "run", (dir / "missing.json").string(), "--db", (dir / "a.db").string()},
             "missing.json"},
        Case{{jamlab(), "status", "--db", "x.db", "--bogus"}, "--bogus"},
        Case{{jamlab(), "run", quickstart(), "--db", (dir / "a.db").string(), "--jobs", "0"},
             "'0': the number of workers at once must be 1 or more"}}) {
    EXPECT_EQ(run(c.args, dir / "log"), 2) << c.args.back();
    const std::string log = slurp(dir / "log");
    EXPECT_NE(log.find(c.says), std::string::npos) << log;
    EXPECT_LT(log.size(), 400u) << log;  // one readable message, not a 309-digit range
  }
  EXPECT_FALSE(fs::exists(dir / "a.db"));
}

TEST(Cli, VersionAndLogLevelAfterTheSubcommand) {
  TempDir dir;
  EXPECT_EQ(run({jamlab(), "--version"}, dir / "v"), 0);
  EXPECT_EQ(slurp(dir / "v").rfind("jamlab ", 0), 0u) << slurp(dir / "v");
  // --log-level is global; given after `validate` it must be accepted, and `off` silences it.
  EXPECT_EQ(run({jamlab(), "validate", quickstart(), "--log-level", "off"}, dir / "l"), 0)
      << slurp(dir / "l");
  EXPECT_EQ(run({jamlab(), "validate", quickstart(), "--log-level", "loud"}, dir / "l2"), 2);
}

TEST(Cli, DatabaseInAMissingDirectoryIsRefusedAndNothingIsCreated) {
  TempDir dir;
  const fs::path db = dir / "no" / "such" / "q.db";
  EXPECT_EQ(run({jamlab(), "run", quickstart(), "--db", db.string()}, dir / "log"), 1);
  const std::string log = slurp(dir / "log");
  EXPECT_NE(log.find((dir / "no" / "such").string() + " does not exist"), std::string::npos) << log;
  EXPECT_FALSE(fs::exists(dir / "no"));
}

TEST(Cli, AFileThatIsNotADatabaseIsNamed) {
  TempDir dir;
  std::ofstream(dir / "notes.db") << "these are my notes, not a database\n";
  for (const char* cmd : {"status", "report"}) {
    EXPECT_EQ(run({jamlab(), cmd, "--db", (dir / "notes.db").string()}, dir / "log"), 1);
    const std::string log = slurp(dir / "log");
    EXPECT_NE(log.find("notes.db: file is not a database"), std::string::npos) << log;
  }
}

TEST(Cli, ExportWritesCsvOrJsonToAFile) {
  TempDir dir;
  const std::string db = (dir / "q.db").string();
  ASSERT_EQ(run({jamlab(), "run", quickstart(), "--db", db, "--executor", "dry-run"}, dir / "d"), 0)
      << slurp(dir / "d");
  // A dry run records nothing but the schema: its migrations are the rows to export.
  ASSERT_EQ(run({jamlab(), "export", "--db", db, "--table", "schema_migrations", "--format", "json",
                 "--out", (dir / "s.json").string()},
                dir / "e"),
            0)
      << slurp(dir / "e");
  const auto rows = nlohmann::ordered_json::parse(slurp(dir / "s.json"));
  ASSERT_TRUE(rows.is_array());
  ASSERT_GE(rows.size(), 4u);
  EXPECT_EQ(rows[0]["version"], 1);
  EXPECT_EQ(rows[0]["name"], "001_initial.sql");
  EXPECT_EQ(rows[0].begin().key(), "version");  // columns keep the table's order
  ASSERT_EQ(run({jamlab(), "export", "--db", db, "--table", "schema_migrations", "--out",
                 (dir / "s.csv").string()},
                dir / "e2"),
            0);
  EXPECT_EQ(slurp(dir / "s.csv").rfind("version,name,", 0), 0u) << slurp(dir / "s.csv");
  EXPECT_EQ(
      run({jamlab(), "export", "--db", db, "--table", "studies", "--format", "xml"}, dir / "e3"),
      2);
}

// `validate` and the dry run refuse what `run` refuses: the worker's checks of each job.
TEST(Cli, ValidateAndDryRunRunTheWorkersChecks) {
  TempDir dir;
  auto study = nlohmann::json::parse(slurp(quickstart()));
  struct Case {
    std::string what;
    std::function<void(nlohmann::json&)> edit;
    std::string says;
  };
  const std::vector<Case> cases = {
      {"misspelled base key", [](nlohmann::json& s) { s["base"]["scene"]["nn"] = 128; }, "nn"},
      {"n as a string", [](nlohmann::json& s) { s["base"]["scene"]["n"] = "128"; }, "scene.n"},
      {"misspelled case key",
       [](nlohmann::json& s) { s["stages"][0]["cases"][0]["scene.materal"] = "glass_beads"; },
       "scene.materal"},
      {"bisection above the densest packing", [](nlohmann::json& s) { s["stages"][0]["hi"] = 0.8; },
       "protocol.phi"},
      {"negative rate in a case",
       [](nlohmann::json& s) { s["stages"][0]["cases"][0]["protocol.rate"] = -1; },
       "protocol.rate"},
  };
  for (const Case& c : cases) {
    nlohmann::json s = study;
    c.edit(s);
    const fs::path file = dir / "s.json";
    std::ofstream(file) << s.dump(2);
    for (const std::vector<std::string>& args :
         {std::vector<std::string>{jamlab(), "validate", file.string()},
          std::vector<std::string>{jamlab(), "run", file.string(), "--db", (dir / "d.db").string(),
                                   "--executor", "dry-run"}}) {
      EXPECT_EQ(run(args, dir / "log"), 2) << c.what << ": " << args[1];
      const std::string log = slurp(dir / "log");
      EXPECT_NE(log.find(c.says), std::string::npos) << c.what << ": " << log;
    }
  }
  EXPECT_FALSE(fs::exists(dir / "d-runs"));  // a dry run records nothing
}

// A small grid: long enough for a few progress lines, short enough for a unit test.
const char* kTinyStudy = R"({
  "name": "tiny", "seed": 3,
  "base": {"scene": {"n": 64, "material": "silicone_droplets"},
           "protocol": {"rate": 0.015, "relax": {"window": 2000, "max_steps": 4000}}},
  "stages": [{"name": "grid", "kind": "grid", "axes": {"protocol.phi": [0.40, 0.50, 0.66, 0.70]}}]
})";

// Without a terminal the log names each job by id, hash and history, shows NULL as "-", and
// gets progress lines with an ETA; --log-file keeps a copy.
TEST(Cli, LogLinesNameTheJobAndProgressComesWithoutATerminal) {
  TempDir dir;
  std::ofstream(dir / "tiny.json") << kTinyStudy;
  ASSERT_EQ(
      run({jamlab(), "run", (dir / "tiny.json").string(), "--db", (dir / "t.db").string(), "--jobs",
           "1", "--progress-every", "0.2", "--log-file", (dir / "jamlab.log").string()},
          dir / "out"),
      0)
      << slurp(dir / "out");
  const std::string log = slurp(dir / "jamlab.log");
  EXPECT_EQ(log, slurp(dir / "out")) << "the log file holds what stderr got";
  EXPECT_NE(log.find("job 1 ("), std::string::npos) << log;
  EXPECT_NE(log.find("history -, phi target 0.4"), std::string::npos) << log;  // grid: none
  EXPECT_NE(log.find("Z=-"), std::string::npos) << log;  // dilute: no contacts, NULL Z
  EXPECT_EQ(log.find("nan"), std::string::npos) << log;
  EXPECT_NE(log.find("progress: "), std::string::npos) << log;
  EXPECT_NE(log.find(" ETA "), std::string::npos) << log;
}

std::string fake_worker() {
  return (test::source_dir() / "tests/orchestrator/fake_worker.sh").string();
}

std::int64_t scalar(const fs::path& db, const std::string& sql) {
  Db d(db);
  Statement q(d, sql);
  q.step();
  return q.int64(0);
}

// jobs, show, retry and clean on a study whose phi = 0.66 job always fails (the fake worker
// exits 4 there) and that gets a second version.
TEST(Cli, JobsShowRetryAndCleanAsTheirHelpSays) {
  TempDir dir;
  auto study = [&](const std::string& phis) {
    std::ofstream(dir / "s.json") << R"({"name": "g", "seed": 1,
      "base": {"scene": {"n": 10}, "protocol": {}},
      "execution": {"max_attempts": 2},
      "stages": [{"name": "grid", "kind": "grid", "axes": {"protocol.phi": [)" +
                                         phis + "]}}]}";
  };
  const std::string db = (dir / "g.db").string();
  const std::vector<std::string> run_cmd = {
      jamlab(), "run", (dir / "s.json").string(), "--db", db, "--worker", fake_worker()};
  study("0.60, 0.66");
  ASSERT_EQ(run(run_cmd, dir / "run1"), 4) << slurp(dir / "run1");

  ASSERT_EQ(run({jamlab(), "jobs", "--db", db, "--state", "failed"}, dir / "jobs"), 0);
  const std::string jobs = slurp(dir / "jobs");
  EXPECT_NE(jobs.find("0.66"), std::string::npos) << jobs;
  EXPECT_EQ(jobs.find("0.6 "), std::string::npos) << jobs;
  EXPECT_NE(jobs.find("1 job(s)"), std::string::npos) << jobs;

  const std::int64_t failed = scalar(db, "SELECT id FROM jobs WHERE state = 'failed'");
  Db d(db);
  Statement h(d, "SELECT substr(hash, 1, 8) FROM jobs WHERE id = ?");
  h.bind(1, failed);
  h.step();
  ASSERT_EQ(run({jamlab(), "show", "--db", db, h.text(0)}, dir / "show"), 0);
  const std::string show = slurp(dir / "show");
  EXPECT_NE(show.find(fmt::format("job {} (", failed)), std::string::npos) << show;
  EXPECT_NE(show.find("failed, 2 attempt(s)"), std::string::npos) << show;
  EXPECT_NE(show.find("job.json:"), std::string::npos) << show;
  EXPECT_NE(show.find("\"phi\": 0.66"), std::string::npos) << show;
  EXPECT_EQ(run({jamlab(), "show", "--db", db, "zzzz"}, dir / "show2"), 1);

  ASSERT_EQ(run({jamlab(), "retry", "--db", db}, dir / "retry"), 0) << slurp(dir / "retry");
  EXPECT_NE(slurp(dir / "retry").find("1 failed job(s) queued again"), std::string::npos);
  EXPECT_EQ(scalar(db, "SELECT COUNT(*) FROM jobs WHERE state = 'pending'"), 1);
  EXPECT_EQ(scalar(db, "SELECT COUNT(*) FROM events WHERE kind = 'job.retry'"), 1);
  // A fresh budget: two more attempts before it fails again.
  ASSERT_EQ(run(run_cmd, dir / "run2"), 4) << slurp(dir / "run2");
  EXPECT_EQ(scalar(db, fmt::format("SELECT attempts FROM jobs WHERE id = {}", failed)), 4);

  // Version 2 no longer asks for phi = 0.60: that job's checkpoints go, its result stays.
  study("0.62");
  ASSERT_EQ(run({jamlab(), "run", (dir / "s.json").string(), "--db", db, "--worker", fake_worker(),
                 "--new-version"},
                dir / "run3"),
            0)
      << slurp(dir / "run3");
  Statement w(d,
              "SELECT a.work_dir FROM attempts a JOIN jobs j ON j.id = a.job_id"
              " WHERE json_extract(j.spec, '$.protocol.phi') = 0.6");
  ASSERT_TRUE(w.step());
  const fs::path old_dir = w.text(0);
  std::ofstream(old_dir / "checkpoint-end.bin") << std::string(1000, 'x');
  ASSERT_EQ(run({jamlab(), "clean", "--db", db, "--dry-run"}, dir / "c1"), 0);
  EXPECT_TRUE(fs::exists(old_dir / "checkpoint-end.bin"));
  ASSERT_EQ(run({jamlab(), "clean", "--db", db}, dir / "c2"), 0) << slurp(dir / "c2");
  EXPECT_NE(slurp(dir / "c2").find("only superseded study versions use"), std::string::npos);
  EXPECT_FALSE(fs::exists(old_dir / "checkpoint-end.bin"));
  EXPECT_TRUE(fs::exists(old_dir / "result.json"));
}

// A one-bisection study for the fake worker (jammed above 0.64), at this tolerance.
void write_bisection_study(const fs::path& file, const std::string& name, double tolerance) {
  std::ofstream(file) << R"({"name": ")" << name << R"(", "seed": 1,
    "base": {"scene": {"n": 10}, "protocol": {}},
    "stages": [{"name": "phi_c", "kind": "bisection", "lo": 0.60, "hi": 0.70,
                "tolerance": )"
                      << tolerance << R"(, "max_probes": 8}]})";
}

// Two versions of one study: report labels each row with its version, and status does not
// count the reused jobs' time, which the first version spent, as the second's.
TEST(Cli, TwoVersionsOfAStudyAreToldApart) {
  TempDir dir;
  auto write = [&](double tolerance) { write_bisection_study(dir / "b.json", "bis", tolerance); };
  const std::string db = (dir / "b.db").string();
  std::vector<std::string> cmd = {jamlab(),   "run",        (dir / "b.json").string(), "--db", db,
                                  "--worker", fake_worker()};
  write(0.02);
  ASSERT_EQ(run(cmd, dir / "r1"), 0) << slurp(dir / "r1");
  std::this_thread::sleep_for(std::chrono::seconds(3));  // versions seconds apart
  write(0.005);
  cmd.push_back("--new-version");
  ASSERT_EQ(run(cmd, dir / "r2"), 0) << slurp(dir / "r2");
  ASSERT_EQ(run({jamlab(), "report", "--db", db}, dir / "report"), 0);
  const std::string report = slurp(dir / "report");
  EXPECT_NE(report.find("[bis v1]"), std::string::npos) << report;
  EXPECT_NE(report.find("[bis v2]"), std::string::npos) << report;
  ASSERT_EQ(run({jamlab(), "status", "--db", db}, dir / "status"), 0);
  const std::string status = slurp(dir / "status");
  EXPECT_NE(status.find("reused from an earlier version"), std::string::npos) << status;
  // The second version's elapsed time starts with it, after the pause.
  const auto v2 = status.find("version 2");
  ASSERT_NE(v2, std::string::npos) << status;
  const auto elapsed = status.find("elapsed ", v2);
  ASSERT_NE(elapsed, std::string::npos) << status;
  EXPECT_LT(std::stod(status.substr(elapsed + 8)), 2.5) << status;
}

// Two studies run into one database (as granular-mu0.3-seeds.json and table1-seeds.json share
// jobs): report --study prints the one named, and a name the database lacks is an error that
// names it and lists the studies there.
TEST(Cli, ReportStudyPicksOneOfTheStudiesOfADatabase) {
  TempDir dir;
  const std::string db = (dir / "two.db").string();
  for (const char* name : {"first", "second"}) {
    write_bisection_study(dir / (std::string(name) + ".json"), name, 0.02);
    ASSERT_EQ(run({jamlab(), "run", (dir / (std::string(name) + ".json")).string(), "--db", db,
                   "--worker", fake_worker()},
                  dir / name),
              0)
        << slurp(dir / name);
  }
  ASSERT_EQ(run({jamlab(), "report", "--db", db}, dir / "all"), 0);
  const std::string all = slurp(dir / "all");
  EXPECT_NE(all.find("[first v1]"), std::string::npos) << all;
  EXPECT_NE(all.find("[second v1]"), std::string::npos) << all;
  ASSERT_EQ(run({jamlab(), "report", "--db", db, "--study", "second"}, dir / "one"), 0);
  const std::string one = slurp(dir / "one");
  EXPECT_EQ(one.find("[first v1]"), std::string::npos) << one;
  EXPECT_NE(one.find("[second v1]"), std::string::npos) << one;
  EXPECT_EQ(run({jamlab(), "report", "--db", db, "--study", "third"}, dir / "bad"), 2);
  const std::string bad = slurp(dir / "bad");
  EXPECT_NE(bad.find("no study 'third'"), std::string::npos) << bad;
  EXPECT_NE(bad.find("first, second"), std::string::npos) << bad;
}

// Workers run from a content-addressed copy beside the database: overwriting the binary a
// study was started with (a rebuild) breaks none of the workers that start next, and a
// history whose results came from two binaries is flagged.
TEST(Cli, WorkersRunFromACopySoARebuildNeitherCrashesNorMixesSilently) {
  TempDir dir;
  const fs::path worker = dir / "bin" / "jamlab-worker";
  fs::create_directories(worker.parent_path());
  fs::copy_file(fake_worker(), worker);
  std::ofstream(dir / "g.json") << R"({"name": "g", "seed": 1,
    "base": {"scene": {"n": 10}, "protocol": {}},
    "stages": [{"name": "grid", "kind": "grid",
                "axes": {"protocol.phi": [0.60, 0.61, 0.62, 0.63, 0.64, 0.65]}}]})";
  const std::string db = (dir / "g.db").string();
  ::setenv("FAKE_WORKER_SLEEP", "0.3", 1);
  const pid_t pid = ::jamlab::test::spawn({jamlab(), "run", (dir / "g.json").string(), "--db", db,
                                           "--jobs", "1", "--worker", worker.string()},
                                          dir / "log");
  // Once the first job is done, "rebuild" the worker: the file becomes garbage.
  for (int i = 0; i < 600; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    try {
      if (fs::exists(db) && scalar(db, "SELECT COUNT(*) FROM results") >= 1) break;
    } catch (const std::exception&) {
    }
  }
  std::ofstream(worker, std::ios::trunc) << "not a program\n";
  EXPECT_EQ(::jamlab::test::wait_exit(pid), 0) << slurp(dir / "log");
  ::setenv("FAKE_WORKER_SLEEP", "0.2", 1);
  EXPECT_EQ(scalar(db, "SELECT COUNT(*) FROM jobs WHERE state = 'done'"), 6);
  EXPECT_EQ(scalar(db, "SELECT COUNT(DISTINCT worker_sha) FROM attempts"), 1);
  EXPECT_EQ(scalar(db, "SELECT COUNT(*) FROM attempts WHERE worker_sha IS NULL"), 0);
  int copies = 0;
  for (const auto& e : fs::directory_iterator(dir / "g-bin"))
    copies += e.path().filename().string().rfind("jamlab-worker-", 0) == 0;
  EXPECT_EQ(copies, 1);

  // A bisection continued by a second version with another build: flagged.
  fs::copy_file(fake_worker(), worker, fs::copy_options::overwrite_existing);
  auto bisection = [&](double tolerance) { write_bisection_study(dir / "b.json", "b", tolerance); };
  const std::string bdb = (dir / "b.db").string();
  bisection(0.02);
  ASSERT_EQ(
      run({jamlab(), "run", (dir / "b.json").string(), "--db", bdb, "--worker", worker.string()},
          dir / "b1"),
      0)
      << slurp(dir / "b1");
  std::ofstream(worker, std::ios::app) << "# rebuilt\n";
  bisection(0.005);
  ASSERT_EQ(run({jamlab(), "run", (dir / "b.json").string(), "--db", bdb, "--worker",
                 worker.string(), "--new-version"},
                dir / "b2"),
            0)
      << slurp(dir / "b2");
  ASSERT_EQ(run({jamlab(), "status", "--db", bdb}, dir / "st"), 0);
  EXPECT_NE(slurp(dir / "st").find("MIXED BUILDS"), std::string::npos) << slurp(dir / "st");
  ASSERT_EQ(run({jamlab(), "report", "--db", bdb}, dir / "rep"), 0);
  EXPECT_NE(slurp(dir / "rep").find("MIXED BUILDS: 2 worker binaries"), std::string::npos)
      << slurp(dir / "rep");
}

// One bisection and a scaling stage of four points, for the fake worker (jammed above 0.64).
void write_bisection_and_scaling_study(const fs::path& file) {
  std::ofstream(file) << R"({"name": "c", "seed": 1,
    "base": {"scene": {"n": 10}, "protocol": {}},
    "stages": [{"name": "phi_c", "kind": "bisection", "lo": 0.60, "hi": 0.70, "tolerance": 0.004,
                "max_probes": 8},
               {"name": "scaling", "kind": "scaling", "bisection": "phi_c",
                "dphi": [0.005, 0.01, 0.02, 0.03], "min_points": 3}]})";
}

// An unjammed packing above phi_c is left out of the fit but recorded, and counted in status,
// report and v_table.
TEST(Cli, ContradictingPackingsAreRecordedAndCounted) {
  TempDir dir;
  write_bisection_and_scaling_study(dir / "c.json");
  const std::string db = (dir / "c.db").string();
  ::setenv("FAKE_WORKER_UNJAMMED", "0.655 0.665", 1);
  const int rc =
      run({jamlab(), "run", (dir / "c.json").string(), "--db", db, "--worker", fake_worker()},
          dir / "run");
  ::unsetenv("FAKE_WORKER_UNJAMMED");
  ASSERT_EQ(rc, 0) << slurp(dir / "run");
  EXPECT_EQ(scalar(db, "SELECT COUNT(*) FROM events WHERE kind = 'history.contradiction'"), 1);
  EXPECT_EQ(scalar(db, "SELECT contradictions FROM v_table"), 1);
  // The fit used the jammed packings only.
  EXPECT_EQ(scalar(db,
                   "SELECT COUNT(*) FROM results WHERE classification = 'unjammed'"
                   " AND phi > 0.65"),
            1);
  ASSERT_EQ(run({jamlab(), "status", "--db", db}, dir / "st"), 0);
  EXPECT_NE(slurp(dir / "st").find("CONTRADICTIONS: 1 packing(s) above phi_c"), std::string::npos)
      << slurp(dir / "st");
  ASSERT_EQ(run({jamlab(), "report", "--db", db}, dir / "rep"), 0);
  EXPECT_NE(slurp(dir / "rep").find("CONTRADICTIONS: 1"), std::string::npos) << slurp(dir / "rep");
}

// The pooled fit of an ensemble is built from its seeds' points: when a seed's own fits are
// ill-conditioned, the ensemble's line says so instead of printing the pooled values bare.
TEST(Cli, EnsembleLineFlagsSeedsWhoseFitsAreIllConditioned) {
  TempDir dir;
  write_bisection_and_scaling_study(dir / "c.json");
  const std::string db = (dir / "c.db").string();
  ASSERT_EQ(run({jamlab(), "run", (dir / "c.json").string(), "--db", db, "--worker", fake_worker()},
                dir / "run"),
            0)
      << slurp(dir / "run");
  const std::string flag = "ILL-CONDITIONED: 1 of 1 seeds fit ill-conditioned alone";
  ASSERT_EQ(run({jamlab(), "report", "--db", db}, dir / "rep"), 0);
  EXPECT_EQ(slurp(dir / "rep").find(flag), std::string::npos) << slurp(dir / "rep");
  {
    Db d(db);
    Statement(d, "UPDATE fits SET quality = 'ill-conditioned', quality_causes = 'planted'").run();
  }
  ASSERT_EQ(run({jamlab(), "report", "--db", db}, dir / "rep2"), 0);
  EXPECT_NE(slurp(dir / "rep2").find(flag), std::string::npos) << slurp(dir / "rep2");
}

// A database an older jamlab is still running: no command migrates it beneath that run (the
// run would go on writing rows without the new columns); once the run is over, they do.
TEST(Cli, NoCommandMigratesADatabaseAnOlderLiveJamlabHolds) {
  TempDir dir;
  const std::string db = (dir / "old.db").string();
  const int older = embedded_migrations()[embedded_migrations().size() - 2].version;
  {
    Db d(db);
    std::vector<Migration> upto(embedded_migrations().begin(), embedded_migrations().end() - 1);
    migrate(d, upto);
    Statement q(d,
                "INSERT INTO sessions (host, pid, command, executor, slots, started_at,"
                " heartbeat_at) VALUES ('elsewhere.example', 4242, 'jamlab run', 'local', 2, ?,"
                " ?)");
    q.bind(1, now_iso()).bind(2, now_iso());
    q.run();
  }
  auto version = [&] {
    Db d(db);
    return schema_version(d);
  };
  ASSERT_EQ(run({jamlab(), "status", "--db", db}, dir / "s1"), 1);
  EXPECT_NE(slurp(dir / "s1").find("pid 4242 on elsewhere.example"), std::string::npos)
      << slurp(dir / "s1");
  EXPECT_NE(slurp(dir / "s1").find(fmt::format("schema version {}", older)), std::string::npos)
      << slurp(dir / "s1");
  EXPECT_NE(run({jamlab(), "run", quickstart(), "--db", db, "--executor", "dry-run"}, dir / "r1"),
            0);
  EXPECT_EQ(version(), older);
  {
    Db d(db);
    d.exec("UPDATE sessions SET heartbeat_at = '2026-01-01T00:00:00.000Z'");
  }
  ASSERT_EQ(run({jamlab(), "status", "--db", db}, dir / "s2"), 0) << slurp(dir / "s2");
  EXPECT_EQ(version(), latest_schema_version());
}

// A session left open by a jamlab that died: status must not show it as alive.
TEST(Cli, StatusTellsADeadOrStaleOrchestratorFromALiveOne) {
  TempDir dir;
  const std::string db = (dir / "q.db").string();
  ASSERT_EQ(run({jamlab(), "run", quickstart(), "--db", db, "--executor", "dry-run"}, dir / "d"),
            0);
  auto open_session = [&](const std::string& host, std::int64_t pid, const std::string& beat) {
    Db d(db);
    d.exec("DELETE FROM sessions");
    Statement q(d,
                "INSERT INTO sessions (host, pid, command, executor, slots, started_at,"
                " heartbeat_at) VALUES (?, ?, 'jamlab run', 'local', 2, ?, ?)");
    q.bind(1, host).bind(2, pid).bind(3, beat).bind(4, beat);
    q.run();
  };
  // This host, a pid that cannot exist (above Linux's pid_max), beating just now.
  open_session(host_name(), 999999999, now_iso());
  ASSERT_EQ(run({jamlab(), "status", "--db", db}, dir / "s1"), 0);
  EXPECT_NE(slurp(dir / "s1").find("DEAD, pid 999999999 is gone"), std::string::npos)
      << slurp(dir / "s1");
  // Another host, last heartbeat long ago.
  open_session("elsewhere.example", 4242, "2026-01-01T00:00:00.000Z");
  ASSERT_EQ(run({jamlab(), "status", "--db", db}, dir / "s2"), 0);
  EXPECT_NE(slurp(dir / "s2").find("STALE, no heartbeat for over 60 s"), std::string::npos)
      << slurp(dir / "s2");
  // Another host beating just now is alive.
  open_session("elsewhere.example", 4242, now_iso());
  ASSERT_EQ(run({jamlab(), "status", "--db", db}, dir / "s3"), 0);
  EXPECT_EQ(slurp(dir / "s3").find("DEAD"), std::string::npos) << slurp(dir / "s3");
  EXPECT_EQ(slurp(dir / "s3").find("STALE"), std::string::npos) << slurp(dir / "s3");
}

}  // namespace
}  // namespace jamlab::orch
