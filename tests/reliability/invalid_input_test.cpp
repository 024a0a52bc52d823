// One test per kind of invalid field, for both parsers of untrusted input: the study
// (parse_study) and the job (parse_job, which the worker and the orchestrator's preflight
// use). Each is refused with a message that names the field and the value.
#include <gtest/gtest.h>

#include "contract/worker_errors.hpp"
#include "core/job.hpp"
#include "reliability_support.hpp"
#include "study/study_error.hpp"
#include "study/study_parser.hpp"

namespace jamlab::orch::rel {
namespace {

using nlohmann::json;

json good_study() {
  return json::parse(R"({"name": "v", "seed": 1,
    "base": {"scene": {"n": 100}, "protocol": {"rate": 0.01}},
    "execution": {"max_attempts": 2, "timeout_s": 60, "hang_s": 30},
    "stages": [
      {"name": "g", "kind": "grid", "axes": {"protocol.phi": [0.6, 0.62]}},
      {"name": "b", "kind": "bisection", "lo": 0.55, "hi": 0.7, "tolerance": 0.001}]})");
}

json good_job() {
  return {{"scene", {{"material", "glass_beads"}, {"n", 100}}},
          {"protocol", {{"phi", 0.6}, {"rate", 20}}}};
}

void study_refused(const std::function<void(json&)>& edit, std::vector<std::string> fragments) {
  json s = good_study();
  edit(s);
  try {
    parse_study(s);
    ADD_FAILURE() << "accepted " << s.dump();
  } catch (const StudyError& e) {
    for (const auto& f : fragments)
      EXPECT_NE(std::string(e.what()).find(f), std::string::npos)
          << "'" << f << "' missing from: " << e.what();
  }
}

void job_refused(const std::function<void(json&)>& edit, const std::string& field,
                 const std::string& fragment) {
  json j = good_job();
  edit(j);
  try {
    jamlab::parse_job(j);
    ADD_FAILURE() << "accepted " << j.dump();
  } catch (const jamlab::InputError& e) {
    EXPECT_EQ(e.field(), field) << e.what();
    EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
  }
}

TEST(InvalidInput, WrongType) {
  study_refused([](json& s) { s["execution"]["max_attempts"] = "three"; },
                {"execution.max_attempts", "\"three\""});
  study_refused([](json& s) { s["stages"][1]["lo"] = true; }, {"stages[1].lo", "true"});
  job_refused([](json& j) { j["scene"]["n"] = "many"; }, "scene.n", "\"many\"");
  job_refused([](json& j) { j["protocol"]["rate"] = json::array({1}); }, "protocol.rate", "[1]");
}

TEST(InvalidInput, OutOfRange) {
  study_refused([](json& s) { s["execution"]["hang_s"] = -1; }, {"execution.hang_s", "-1"});
  study_refused([](json& s) { s["stages"][1]["tolerance"] = 0; }, {"stages[1].tolerance", "0"});
  job_refused([](json& j) { j["protocol"]["phi"] = 0.8; }, "protocol.phi", "0.8");
  job_refused([](json& j) { j["scene"]["n"] = -5; }, "scene.n", "-5");
}

TEST(InvalidInput, UnknownKey) {
  study_refused([](json& s) { s["execution"]["hang"] = 10; }, {"execution.hang", "unknown"});
  study_refused([](json& s) { s["stages"][1]["tolerence"] = 0.01; },
                {"stages[1].tolerence", "unknown"});
  job_refused([](json& j) { j["protocol"]["speed"] = 1; }, "protocol.speed", "unknown field");
}

TEST(InvalidInput, MissingKey) {
  study_refused([](json& s) { s.erase("stages"); }, {"stages", "is required"});
  study_refused([](json& s) { s["stages"][1].erase("hi"); }, {"stages[1].hi"});
  job_refused([](json& j) { j["scene"].erase("n"); }, "scene.n", "required");
  job_refused([](json& j) { j.erase("protocol"); }, "protocol", "required");
}

TEST(InvalidInput, EmptyGrid) {
  study_refused([](json& s) { s["stages"][0]["axes"]["protocol.phi"] = json::array(); },
                {"stages[0].axes", "protocol.phi"});
  study_refused([](json& s) { s["stages"][0]["axes"] = json::object(); }, {"stages[0]"});
  study_refused([](json& s) { s["stages"] = json::array(); }, {"stages"});
}

// JSON has no NaN or infinity; spelled as strings they are strings, refused as the wrong type
// rather than parsed into a number.
TEST(InvalidInput, NanAndInfinityAsStrings) {
  for (const char* text : {"NaN", "nan", "Infinity", "-inf", "1e999"}) {
    SCOPED_TRACE(text);
    study_refused([&](json& s) { s["stages"][1]["lo"] = text; }, {"stages[1].lo", text});
    study_refused([&](json& s) { s["execution"]["timeout_s"] = text; },
                  {"execution.timeout_s", text});
    job_refused([&](json& j) { j["protocol"]["phi"] = text; }, "protocol.phi", text);
    job_refused([&](json& j) { j["protocol"]["rate"] = text; }, "protocol.rate", text);
    job_refused([&](json& j) { j["scene"]["radius"] = text; }, "scene.radius", text);
  }
  // Numbers beyond double range in the file itself: refused as not valid JSON.
  TempDir dir;
  std::ofstream(dir / "s.json") << R"({"name": "x", "base": {"scene": {}, "protocol": {}},
    "stages": [{"name": "b", "kind": "bisection", "lo": 1e999, "hi": 0.7, "tolerance": 0.01}]})";
  try {
    load_study(dir / "s.json");
    ADD_FAILURE() << "accepted 1e999";
  } catch (const StudyError& e) {
    EXPECT_NE(std::string(e.what()).find("not valid JSON"), std::string::npos) << e.what();
  }
  std::ofstream(dir / "j.json") << R"({"scene": {"material": "glass_beads", "n": 100},
    "protocol": {"phi": 0.6, "rate": 1e999}})";
  EXPECT_THROW(jamlab::read_job_file((dir / "j.json").string()), jamlab::InputError);
}

// Refused before anything is allocated, with the memory it would need.
TEST(InvalidInput, HugeNIsRefusedUpFrontWithTheMemoryItWouldNeed) {
  job_refused([](json& j) { j["scene"]["n"] = 100000000; }, "scene.n", "GB of memory");
  // Through `jamlab run`: the preflight asks the real worker, nothing is created.
  fs::path worker = test::bin_dir() / "jamlab-worker";
  if (!fs::exists(worker)) GTEST_SKIP() << worker << " is not built";
  TempDir dir;
  std::ofstream(dir / "study.json") << R"({"name": "huge",
    "base": {"scene": {"material": "glass_beads", "n": 50000000}, "protocol": {"rate": 20}},
    "stages": [{"name": "g", "kind": "grid", "axes": {"protocol.phi": [0.6]}}]})";
  int rc = run({jamlab(), "run", (dir / "study.json").string(), "--db", (dir / "h.db").string()},
               dir / "log");
  EXPECT_EQ(rc, 2);
  const std::string log = slurp(dir / "log");
  EXPECT_NE(log.find("scene.n"), std::string::npos) << log;
  EXPECT_NE(log.find("GB of memory"), std::string::npos) << log;
  EXPECT_FALSE(fs::exists(dir / "h.db"));
}

}  // namespace
}  // namespace jamlab::orch::rel
