// Findings of the job fuzzer, reduced to the exact input: each test states the behaviour the
// worker contract asks for (bad input -> jamlab::InputError naming the field, exit code 2) and
// fails until the engine is fixed.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <limits>
#include <string>

#include "contract/worker_errors.hpp"
#include "core/job.hpp"
#include "fuzz_util.hpp"
#include "measure/measure_settings.hpp"

namespace jamlab::fuzz {
namespace {

using nlohmann::json;

json good() {
  return {{"scene", {{"material", "glass_beads"}, {"n", 100}}},
          {"protocol", {{"phi", 0.6}, {"rate", 20}}}};
}

// Runs `f` and describes what it threw ("" when it threw InputError with a sane message).
template <class F>
std::string refusal_problem(F f) {
  try {
    f();
    return "accepted";
  } catch (const InputError& e) {
    const std::string what = e.what();
    if (e.field().empty()) return "InputError with an empty field: '" + printable(what) + "'";
    if (what.rfind(e.field() + ": ", 0) != 0)
      return "what() '" + printable(what) + "' does not start with field '" + printable(e.field()) +
             "'";
    return "";
  } catch (const std::exception& e) {
    return "threw " + exception_text(e);
  }
}

// read_job_file catches only json::parse_error; nlohmann reports a number overflow as
// json::out_of_range (406), which escapes as an internal error (exit 4 instead of 2).
TEST(JobFinding, ReadJobFileNumberOverflowIsAnInputError) {
  TempDir dir("finding");
  const std::string path = dir.file("job.json");
  write_file(path, R"({"scene": {"material": "glass_beads", "n": 100, "radius": 1e999},
                       "protocol": {"phi": 0.6, "rate": 20}})");
  EXPECT_EQ(refusal_problem([&] { (void)read_job_file(path); }), "");
}

// std::filesystem::exists throws filesystem_error (ENAMETOOLONG) for a path component over
// NAME_MAX; parse_start lets it escape.
TEST(JobFinding, OverlongStartPathIsAnInputError) {
  json j = good();
  j["protocol"]["start"] = {{"kind", "checkpoint"}, {"path", std::string(300, 'w')}};
  EXPECT_EQ(refusal_problem([&] { (void)parse_job(j, "/tmp"); }), "");
}

// An unknown top-level key "" yields InputError with an empty field ("": unknown field).
TEST(JobFinding, EmptyTopLevelKeyNamesAField) {
  json j = good();
  j[""] = json::object();
  EXPECT_EQ(refusal_problem([&] { (void)parse_job(j); }), "");
}

// A key holding U+0000 (valid JSON: "\u0000") cuts what() short at the NUL, so the message
// loses its problem text (runtime_error keeps a C string).
TEST(JobFinding, KeyWithNulKeepsTheWholeMessage) {
  const json j = json::parse(R"({"scene": {"material": "glass_beads", "n": 100, "a\u0000b": 1},
                                 "protocol": {"phi": 0.6, "rate": 20}})");
  EXPECT_EQ(refusal_problem([&] { (void)parse_job(j); }), "");
  const json m = json::parse(R"({"rdf": {"r\u0000max": 1}})");
  EXPECT_EQ(refusal_problem([&] { (void)measure::parse_measure_settings(m); }), "");
}

// describe() cuts values at 57 bytes, in the middle of a multi-byte UTF-8 character: the
// message is then not valid UTF-8 and nlohmann::json refuses to dump it into result.json.
TEST(JobFinding, InputErrorMessageIsValidUtf8) {
  json j = good();
  std::string s;
  for (int k = 0; k < 40; ++k) s += "\xc3\xa9";  // e-acute, 2 bytes each
  j["scene"]["colour"] = "x" + s;  // unknown field: describe() cuts at 57 bytes, inside a character
  try {
    (void)parse_job(j);
    FAIL() << "accepted";
  } catch (const InputError& e) {
    EXPECT_NO_THROW((void)json({{"message", e.what()}}).dump()) << printable(e.what());
  }
}

// Extreme but accepted inputs make derived defaults non-finite: surface_tension 2e307 gives
// damping = inf; radius 1e294 gives pressure_floor / kinetic_floor = inf (dumped as null).
TEST(JobFinding, DerivedDefaultsAreFinite) {
  const json cases[] = {
      json::parse(R"({"scene": {"force_law": "emulsion_nonlinear", "n": 32, "radius": 1e-6,
                     "density": 1000, "surface_tension": 2e307},
                     "protocol": {"phi": 0.3, "rate": 0.01, "phi_start": 0.1}})"),
      json::parse(R"({"scene": {"force_law": "emulsion_nonlinear", "n": 32, "radius": 1e294,
                     "density": 1000, "surface_tension": 9.8e-3},
                     "protocol": {"phi": 0.3, "rate": 0.01, "phi_start": 0.1}})")};
  for (const json& j : cases) {
    SCOPED_TRACE(j.dump());
    try {
      const JobSpec spec = parse_job(j);
      EXPECT_TRUE(std::isfinite(spec.scene.damping)) << spec.scene.damping;
      EXPECT_TRUE(std::isfinite(spec.protocol.relax.pressure_floor))
          << spec.protocol.relax.pressure_floor;
      EXPECT_TRUE(std::isfinite(spec.protocol.relax.kinetic_floor))
          << spec.protocol.relax.kinetic_floor;
    } catch (const InputError&) {
      // refusing such a scene is fine too
    }
  }
}

// Integers between 9e18 and 2^64 are clamped to INT64_MAX before the range check, so an
// out-of-range seed is silently changed instead of refused.
TEST(JobFinding, OutOfRangeSeedIsRefusedNotClamped) {
  json j = good();
  j["scene"]["seed"] = std::numeric_limits<unsigned long long>::max();
  EXPECT_THROW((void)parse_job(j), InputError);
  j["scene"]["seed"] = 9100000000000000000ULL;  // within [0, INT64_MAX]: must be kept as given
  try {
    EXPECT_EQ(parse_job(j).scene.seed, 9100000000000000000ULL);
  } catch (const InputError& e) {
    ADD_FAILURE() << e.what();
  }
}

// A relative start path resolved against a relative base directory stays relative, and
// parsing resolved() again prefixes the base directory a second time: "./p" -> "././p".
TEST(JobFinding, ResolvedStartPathIsIdempotentForRelativeBaseDir) {
  TempDir dir("finding");
  write_file(dir.file("start.extxyz"), "x\n");
  const std::string rel_base = std::filesystem::relative(dir.path()).string();
  json j = good();
  j["protocol"]["start"] = {{"kind", "extxyz"}, {"path", "start.extxyz"}};
  const JobSpec spec = parse_job(j, rel_base);
  const JobSpec again = parse_job(spec.resolved(), rel_base);
  EXPECT_EQ(again.resolved()["protocol"]["start"], spec.resolved()["protocol"]["start"]);
}

// Deep nesting: nlohmann parses it iteratively, but parse_job copies the job (spec.source =
// job, its first statement) and describe() dumps values, both recursively: a 200000-deep
// array overflows the stack (SIGSEGV) instead of being refused. Run in a child process so the crash
// does not take the suite down.
TEST(JobFinding, DeeplyNestedJobDoesNotCrash) {
  GTEST_FLAG_SET(death_test_style, "threadsafe");
  const int depth = 200000;
  // What read_job_file does with such a file: json::parse (fine) then parse_job (crashes).
  const std::string text = R"({"scene": {"material": )" + std::string(depth, '[') +
                           std::string(depth, ']') +
                           R"(, "n": 1}, "protocol": {"phi": 0.6, "rate": 20}})";
  EXPECT_EXIT(
      {
        try {
          (void)parse_job(json::parse(text));
        } catch (const InputError&) {
          std::_Exit(0);
        } catch (...) {
          std::_Exit(3);
        }
        std::_Exit(4);
      },
      ::testing::ExitedWithCode(0), "");
}

}  // namespace
}  // namespace jamlab::fuzz
