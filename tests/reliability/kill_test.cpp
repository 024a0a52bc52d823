// `jamlab run` killed with SIGKILL at seed-chosen moments of one study, restarted after each
// kill until it completes: the study must end exactly where an uninterrupted run ends (every
// result row, every bisection and phi_c, every fit, bit for bit), with no job run twice to
// completion and none missing. The workers are fault_worker.sh (deterministic power laws), so
// that two dozen kills fit in well under a minute; the real worker's kill-and-resume is
// tests/orchestrator/test_end_to_end.cpp.
//
// JAMLAB_KILL_SEED picks the moments (default 20261213); JAMLAB_RELIABILITY_LONG=1 kills 100
// times instead of 30.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <chrono>
#include <map>
#include <random>
#include <set>
#include <thread>

#include "reliability_support.hpp"

namespace jamlab::orch::rel {
namespace {

const char* kStudy = R"({
  "name": "kills", "seed": 3,
  "base": {"scene": {"n": 10}, "protocol": {"rate": 0.01}},
  "execution": {"max_attempts": 3, "timeout_s": 300, "hang_s": 60},
  "stages": [
    {"name": "phi_c", "kind": "bisection",
     "axes": {"scene.force_law": ["emulsion_linear", "hertz_mindlin"]},
     "lo": 0.55, "hi": 0.70, "tolerance": 0.01, "max_probes": 10},
    {"name": "scaling", "kind": "scaling", "bisection": "phi_c",
     "dphi": [0.005, 0.01, 0.02, 0.04, 0.08], "min_points": 4},
    {"name": "grid", "kind": "grid", "axes": {"protocol.phi": GRID}}
  ]})";

// Four grid points; the long run has 64, so that a hundred kills fit into one study (the
// workers go on while jamlab is dead, so a small study completes whatever the kills).
std::string study_text() {
  std::string grid = "[0.60, 0.62, 0.66, 0.68]";
  if (long_run()) {
    grid = "[";
    for (int k = 0; k < 64; ++k) grid += (k ? ", " : "") + fmt::format("{:.4f}", 0.56 + 0.0025 * k);
    grid += "]";
  }
  std::string s = kStudy;
  s.replace(s.find("GRID"), 4, grid);
  return s;
}

std::map<std::string, int> ledger_counts(const fs::path& ledger) {
  std::map<std::string, int> n;
  std::istringstream in(slurp(ledger));
  std::string sum, dir;
  while (in >> sum >> dir) ++n[sum];
  return n;
}

std::uint64_t seed_from_env() {
  const char* s = std::getenv("JAMLAB_KILL_SEED");
  return s ? std::strtoull(s, nullptr, 10) : 20261213ULL;
}

TEST(Reliability, SigkillAtSeededMomentsEqualsUninterrupted) {
  TempDir dir;
  std::ofstream(dir / "study.json") << study_text();
  auto cmd = [&](const fs::path& db) {
    return std::vector<std::string>{
        jamlab(),    "--log-level", "warn", "run",      (dir / "study.json").string(), "--db",
        db.string(), "--jobs",      "2",    "--worker", fault_worker().string()};
  };

  // The reference: one uninterrupted run.
  fault_env("", "0.15", (dir / "a.ledger").string());
  auto t0 = std::chrono::steady_clock::now();
  ASSERT_EQ(run(cmd(dir / "a.db"), dir / "a.log"), 0) << slurp(dir / "a.log");
  const double reference_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  Reader a(dir / "a.db");
  const long long events_total = a.scalar("SELECT COUNT(*) FROM events").value_or(0);
  const long long jobs_total = a.scalar("SELECT COUNT(*) FROM jobs").value_or(0);
  ASSERT_GT(jobs_total, 20);

  // The same study, killed again and again.
  const int target_kills = long_run() ? 100 : 30;
  const std::uint64_t seed = seed_from_env();
  std::mt19937_64 rng(seed);
  fault_env("", "0.15", (dir / "b.ledger").string());
  const fs::path b = dir / "b.db";
  int kills = 0, time_kills = 0, event_kills = 0, restarts = 0;
  std::set<long long> points;  // the event count at each kill: where in the study it hit
  int final_rc = -1;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(600);
  while (std::chrono::steady_clock::now() < deadline) {
    long long before = 0;
    {
      Reader r(b);
      before = r.scalar("SELECT COUNT(*) FROM events").value_or(0);
    }
    // What ends this run: a time offset after the start (startup, preflight, recovery and
    // re-attachment are hit that way), or a number of further events plus a jitter.
    const bool kill_this = kills < target_kills;
    const bool by_time = std::uniform_int_distribution<int>(0, 3)(rng) == 0;
    const long long left = std::max<long long>(events_total - before, 8);
    // Half the even share of what is left, so that the study cannot end before the kills do
    // on a fast, idle machine (workers go on while jamlab is dead).
    const long long span = std::max<long long>(2, left / std::max(1, 2 * (target_kills - kills)));
    const long long more = std::uniform_int_distribution<long long>(1, span)(rng);
    const auto offset = std::chrono::milliseconds(std::uniform_int_distribution<int>(0, 400)(rng));
    const auto jitter = std::chrono::milliseconds(std::uniform_int_distribution<int>(0, 40)(rng));

    const pid_t pid = spawn(cmd(b), dir / "b.log");
    ASSERT_GT(pid, 0);
    ++restarts;
    const auto started = std::chrono::steady_clock::now();
    std::optional<int> rc;
    bool killed = false;
    while (!(rc = poll_exit(pid))) {
      if (kill_this) {
        bool now = false;
        if (by_time) {
          now = std::chrono::steady_clock::now() - started >= offset;
        } else {
          Reader r(b);
          now = r.scalar("SELECT COUNT(*) FROM events").value_or(0) >= before + more;
          if (now) std::this_thread::sleep_for(jitter);
        }
        if (now) {
          ::kill(pid, SIGKILL);
          rc = wait_exit(pid);
          killed = true;
          break;
        }
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(3));
    }
    if (killed && *rc == 128 + SIGKILL) {
      ++kills;
      (by_time ? time_kills : event_kills)++;
      Reader r(b);
      points.insert(r.scalar("SELECT COUNT(*) FROM events").value_or(-1));
      continue;
    }
    final_rc = *rc;  // it finished (or failed) before the kill
    break;
  }
  fault_env("", "");
  ASSERT_EQ(final_rc, 0) << slurp(dir / "b.log");

  // Everything the study computed, compared row by row.
  const auto want = study_fingerprint(dir / "a.db");
  const auto got = study_fingerprint(b);
  int mismatches = 0;
  std::string first;
  for (std::size_t i = 0; i < std::max(want.size(), got.size()); ++i) {
    const std::string w = i < want.size() ? want[i] : "<missing>";
    const std::string g = i < got.size() ? got[i] : "<missing>";
    if (w != g) {
      if (mismatches++ < 3) first += "want: " + w + "\n got: " + g + "\n";
    }
  }

  Reader r(b);
  const long long twice = r.scalar(
                               "SELECT COUNT(*) FROM (SELECT job_id FROM attempts WHERE "
                               "state='succeeded' GROUP BY job_id HAVING COUNT(*) > 1)")
                              .value_or(-1);
  const long long not_done =
      r.scalar("SELECT COUNT(*) FROM jobs WHERE state != 'done'").value_or(-1);
  const long long running =
      r.scalar("SELECT COUNT(*) FROM attempts WHERE state='running'").value_or(-1);
  const long long lost = r.scalar("SELECT COUNT(*) FROM attempts WHERE state='lost'").value_or(-1);
  const long long adopted =
      r.scalar("SELECT COUNT(*) FROM events WHERE kind='attempt.reattached'").value_or(-1);
  const long long recovered =
      r.scalar("SELECT COUNT(*) FROM events WHERE kind='attempt.recovered'").value_or(-1);
  const long long died =
      r.scalar("SELECT COUNT(*) FROM sessions WHERE end_reason='died'").value_or(-1);
  const auto runs_a = ledger_counts(dir / "a.ledger");
  const auto runs_b = ledger_counts(dir / "b.ledger");
  int ran_twice = 0, completions = 0;
  for (const auto& [job, n] : runs_b) {
    completions += n;
    if (n > 1) ++ran_twice;
  }

  std::printf(
      "[reliability] seed %llu: %d SIGKILLs survived (%d at time offsets, %d at event counts; "
      "%zu distinct points of %lld events), %d starts; uninterrupted run %.1f s\n",
      static_cast<unsigned long long>(seed), kills, time_kills, event_kills, points.size(),
      events_total, restarts, reference_s);
  std::printf(
      "[reliability] after the kills: %lld attempts re-attached, %lld finished unwatched and "
      "ingested, %lld lost and re-run, %lld sessions closed as died\n",
      adopted, recovered, lost, died);
  std::printf(
      "[reliability] results compared: %zu rows (%lld jobs), mismatches: %d; worker runs to "
      "completion: %d for %zu jobs (%d jobs ran twice)\n",
      want.size(), jobs_total, mismatches, completions, runs_b.size(), ran_twice);

  EXPECT_GE(kills, 20);
  EXPECT_GE(points.size(), 20u);
  EXPECT_EQ(mismatches, 0) << first;
  EXPECT_EQ(want.size(), got.size());
  EXPECT_EQ(twice, 0) << "a job has two succeeded attempts";
  EXPECT_EQ(not_done, 0);
  EXPECT_EQ(running, 0);
  EXPECT_EQ(ran_twice, 0) << "a job's worker ran to completion twice";
  EXPECT_EQ(static_cast<long long>(runs_b.size()), jobs_total) << "a job never completed";
  EXPECT_EQ(runs_a.size(), runs_b.size());
}

}  // namespace
}  // namespace jamlab::orch::rel
