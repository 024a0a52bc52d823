// Seeded mutation fuzz of the study parser (parse_study, load_study): whatever the input,
// it returns a study or throws StudyError whose every problem is a non-empty message; nothing
// else escapes, nothing hangs (each execution is timed), and an accepted study parses again
// to the same content hash. Seeds: tests/fuzz/corpus/studies. JAMLAB_RELIABILITY_LONG=1
// runs ten times as many executions.
#include <gtest/gtest.h>

#include <chrono>
#include <cstdlib>
#include <nlohmann/json.hpp>

#include "fuzz_util.hpp"
#include "study/study_error.hpp"
#include "study/study_parser.hpp"

namespace jamlab::fuzz {
namespace {

using nlohmann::json;
using orch::StudyError;

constexpr std::uint64_t kSeed = 0x57ad1e5ULL;

std::vector<json> corpus() {
  std::vector<json> out;
  for (const auto& e : std::filesystem::directory_iterator(corpus_dir() / "studies"))
    if (e.path().extension() == ".json") out.push_back(json::parse(read_file(e.path().string())));
  return out;
}

json interesting(Rng& rng) {
  static const std::vector<json> values = {
      nullptr,
      true,
      false,
      0,
      -1,
      1,
      0.5,
      -0.5,
      1e-300,
      1e300,
      -1e300,
      1e18,
      2147483648LL,
      -9223372036854775807LL - 1,
      18446744073709551615ULL,
      0.74,
      0.7400001,
      1e-17,
      "",
      "NaN",
      "nan",
      "Infinity",
      "-inf",
      "1e999",
      "infinity",
      "grid",
      "bisection",
      "scaling",
      "protocol.phi",
      "scene.n",
      "scene.friction",
      "protocol.start.path",
      "phi_c",
      std::string(300, 'x'),
      "\xff\xfe",
      json::array(),
      json::object(),
      json::array({1, 2, 3}),
      json::array({"a", nullptr}),
      json::object({{"min", 1e-4}, {"max", 0.1}, {"count", 5}}),
      json::object({{"min", 0.1}, {"max", 1e-4}, {"count", -1}}),
      json::object({{"protocol.phi", json::array({0.6})}}),
      json::object({{"scene.n", json::array()}})};
  return rng.pick(values);
}

// Collects pointers to every value in the tree (the root included).
void nodes(json& j, std::vector<json*>& out) {
  out.push_back(&j);
  if (j.is_structured())
    for (auto& v : j) nodes(v, out);
}

void mutate(json& root, Rng& rng) {
  std::vector<json*> all;
  nodes(root, all);
  json& n = *all[rng.below(all.size())];
  switch (rng.below(7)) {
    case 0:
      n = interesting(rng);
      break;
    case 1:  // delete a member or an element
      if (n.is_object() && !n.empty()) {
        auto it = n.begin();
        std::advance(it, rng.below(n.size()));
        n.erase(it);
      } else if (n.is_array() && !n.empty()) {
        n.erase(rng.below(n.size()));
      }
      break;
    case 2:  // add a member: known or unknown names
      if (n.is_object()) {
        static const std::vector<std::string> keys = {"name",
                                                      "seed",
                                                      "base",
                                                      "execution",
                                                      "stages",
                                                      "kind",
                                                      "lo",
                                                      "hi",
                                                      "tolerance",
                                                      "axes",
                                                      "cases",
                                                      "dphi",
                                                      "bisection",
                                                      "replicas",
                                                      "max_probes",
                                                      "hang_s",
                                                      "timeout_s",
                                                      "max_attempts",
                                                      "threads_per_worker",
                                                      "jammed",
                                                      "pressure_above",
                                                      "branching",
                                                      "probes_per_round",
                                                      "min_points",
                                                      "bogus",
                                                      "",
                                                      "protocol.phi"};
        n[rng.pick(keys)] = interesting(rng);
      }
      break;
    case 3:  // duplicate an element (a second stage of the same name, a repeated axis value)
      if (n.is_array() && !n.empty()) n.push_back(n[rng.below(n.size())]);
      break;
    case 4:  // nudge a number
      if (n.is_number()) n = n.get<double>() * (rng.chance(0.5) ? -1 : 1e3) + 1e-9;
      break;
    case 5:  // wrap in an array or an object
      n = rng.chance(0.5) ? json::array({n}) : json::object({{"x", n}});
      break;
    default:  // deep nesting
      for (int k = 0; k < 50; ++k) n = json::array({n});
      break;
  }
}

std::string dump(const json& j) {
  return j.dump(-1, ' ', false, json::error_handler_t::replace);
}

struct Timer {
  double worst = 0;
  std::chrono::steady_clock::time_point t0 = std::chrono::steady_clock::now();
  void lap() {
    auto t = std::chrono::steady_clock::now();
    worst = std::max(worst, std::chrono::duration<double>(t - t0).count());
    t0 = t;
  }
};

void check_study(const json& j, Tally& t) {
  ++t.executions;
  try {
    orch::Study s = orch::parse_study(j);
    ++t.accepted;
    orch::Study again = orch::parse_study(s.spec);
    if (again.content_hash != s.content_hash)
      t.violation("accepted study parses again to another hash: " + printable(dump(j)));
  } catch (const StudyError& e) {
    ++t.rejected;
    if (e.problems().empty()) t.violation("StudyError without problems: " + printable(dump(j)));
    for (const auto& p : e.problems())
      if (p.empty()) t.violation("empty problem message: " + printable(dump(j)));
  } catch (const std::exception& e) {
    t.violation("parse_study threw " + exception_text(e) + " on " + printable(dump(j)));
  } catch (...) {
    t.violation("parse_study threw a non-std exception on " + printable(dump(j)));
  }
}

TEST(StudyFuzz, CorpusStudiesAreValid) {
  const auto seeds = corpus();
  ASSERT_GE(seeds.size(), 3u);
  for (const auto& s : seeds) EXPECT_NO_THROW(orch::parse_study(s)) << s.dump();
}

TEST(StudyFuzz, StructuralMutationsKeepTheInvariant) {
  const auto seeds = corpus();
  Rng rng(kSeed);
  Tally t;
  Timer timer;
  const int n = 20000 * fuzz_scale();
  for (int k = 0; k < n; ++k) {
    json j = rng.pick(seeds);
    const int edits = 1 + static_cast<int>(rng.below(4));
    for (int e = 0; e < edits; ++e) mutate(j, rng);
    check_study(j, t);
    timer.lap();
  }
  t.print("parse_study structural");
  std::printf("[fuzz] slowest parse_study execution: %.3f s\n", timer.worst);
  EXPECT_EQ(t.violations, 0);
  EXPECT_GT(t.accepted, 50) << "the mutations should leave some studies valid";
  EXPECT_LT(timer.worst, 2.0) << "an execution took too long (a hang?)";
}

TEST(StudyFuzz, TextualMutationsKeepTheInvariant) {
  TempDir dir("studies-text");
  std::vector<std::string> texts;
  for (const auto& e : std::filesystem::directory_iterator(corpus_dir() / "studies"))
    if (e.path().extension() == ".json") texts.push_back(read_file(e.path().string()));
  Rng rng(kSeed + 1);
  Tally t;
  Timer timer;
  const int n = 10000 * fuzz_scale();
  const std::string file = dir.file("study.json");
  for (int k = 0; k < n; ++k) {
    std::string s = rng.pick(texts);
    const int edits = 1 + static_cast<int>(rng.below(3));
    for (int e = 0; e < edits; ++e)
      s = rng.chance(0.5) ? mutate_bytes(s, rng) : mutate_lines(s, ',', rng);
    write_file(file, s);
    ++t.executions;
    try {
      orch::load_study(file);
      ++t.accepted;
    } catch (const StudyError& e) {
      ++t.rejected;
      for (const auto& p : e.problems())
        if (p.empty()) t.violation("empty problem message: " + printable(s));
    } catch (const std::exception& e) {
      t.violation("load_study threw " + exception_text(e) + " on " + printable(s));
    }
    timer.lap();
  }
  t.print("load_study textual");
  std::printf("[fuzz] slowest load_study execution: %.3f s\n", timer.worst);
  EXPECT_EQ(t.violations, 0);
  EXPECT_LT(timer.worst, 2.0);
}

}  // namespace
}  // namespace jamlab::fuzz
