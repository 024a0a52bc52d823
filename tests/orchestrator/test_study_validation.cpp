#include <gtest/gtest.h>

#include <cstdlib>
#include <set>

#include "study/job_builder.hpp"
#include "study/study_parser.hpp"
#include "test_support.hpp"
#include "util/json_path.hpp"

namespace jamlab::orch {
namespace {

using nlohmann::json;

json valid() {
  return json::parse(R"({
    "name": "v", "seed": 1,
    "base": {"scene": {"n": 100}, "protocol": {"rate": 0.01}},
    "stages": [
      {"name": "g", "kind": "grid", "axes": {"protocol.phi": [0.6, 0.62], "scene.friction": [0.3, "infinity"]}},
      {"name": "b", "kind": "bisection", "lo": 0.55, "hi": 0.7, "tolerance": 0.001},
      {"name": "s", "kind": "scaling", "bisection": "b", "dphi": {"min": 1e-4, "max": 1e-1, "count": 6}}
    ]})");
}

// Expects exactly one problem mentioning every fragment (the path, the value).
void expect_problem(const json& study, std::vector<std::string> fragments) {
  try {
    parse_study(study);
    FAIL() << "expected a StudyError";
  } catch (const StudyError& e) {
    ASSERT_EQ(e.problems().size(), 1u) << e.what();
    for (const auto& f : fragments)
      EXPECT_NE(e.problems()[0].find(f), std::string::npos)
          << "'" << f << "' missing from: " << e.problems()[0];
  }
}

TEST(StudyValidation, ValidStudyParses) {
  Study s = parse_study(valid());
  ASSERT_EQ(s.stages.size(), 3u);
  EXPECT_EQ(s.stages[0].combinations.size(), 4u);
  EXPECT_EQ(s.stages[1].combinations.size(), 1u);
  EXPECT_EQ(s.stages[2].scaling.dphi.size(), 6u);
  EXPECT_NEAR(s.stages[2].scaling.dphi.front(), 1e-4, 1e-15);
  EXPECT_NEAR(s.stages[2].scaling.dphi.back(), 1e-1, 1e-12);
  EXPECT_EQ(s.content_hash.size(), 64u);
}

TEST(StudyValidation, ShippedStudiesAreValid) {
  int checked = 0;
  for (const auto& e :
       std::filesystem::recursive_directory_iterator(test::source_dir() / "studies"))
    if (e.path().extension() == ".json") {
      EXPECT_NO_THROW(load_study(e.path())) << e.path();
      ++checked;
    }
  EXPECT_GE(checked, 8);  // studies/ and studies/zhang-makse-2005/
}

// Every history of a bisection stage, by its job spec with the given fields removed.
std::multiset<std::string> specs_without(const Study& s, const std::string& stage_name,
                                         std::initializer_list<const char*> fields) {
  std::multiset<std::string> out;
  for (const Stage& st : s.stages)
    if (st.name == stage_name)
      for (const json& combo : st.combinations) {
        json spec = make_history(s, combo).spec;
        for (const char* field : fields) erase_dotted(spec, field);
        out.insert(spec.dump());
      }
  return out;
}

std::multiset<std::string> specs_without_method(const Study& s, const std::string& stage_name) {
  return specs_without(s, stage_name, {"protocol.relax.method"});
}

// table1-damped-md.json and emulsion-methods.json pin the emulsion seeds to those table1.json
// derives, so that both methods relax the same packings and share jobs with table1.json. An
// edit to table1.json's emulsion cases changes its derived seeds and breaks the pairing.
TEST(StudyValidation, MethodStudiesRelaxTable1sPackings) {
  const auto dir = test::source_dir() / "studies" / "zhang-makse-2005";
  const Study fire = load_study(dir / "table1.json");
  const Study md = load_study(dir / "table1-damped-md.json");
  const Study both = load_study(dir / "emulsion-methods.json");
  const auto want = specs_without_method(fire, "phi_c_emulsion");
  ASSERT_EQ(want.size(), 2u);
  EXPECT_EQ(specs_without_method(md, "phi_c_emulsion"), want);
  EXPECT_EQ(specs_without_method(both, "phi_c_emulsion_fire"), want);
  EXPECT_EQ(specs_without_method(both, "phi_c_emulsion_md"), want);
  for (const Stage& st : md.stages)
    for (const json& combo : st.combinations) {
      const auto method = get_dotted(make_history(md, combo).spec, "protocol.relax.method");
      EXPECT_TRUE(!method || *method == "damped_md") << st.name << ": " << method->dump();
    }
  for (const char* granular : {"phi_c_mu0.3", "phi_c_muinf"})
    EXPECT_EQ(specs_without_method(md, granular), specs_without_method(fire, granular)) << granular;
}

const Stage& stage_named(const Study& s, const std::string& name) {
  for (const Stage& st : s.stages)
    if (st.name == name) return st;
  throw std::runtime_error(s.name + " has no stage " + name);
}

// A stage's JSON without the names that only place it in its study.
json stage_body(const Stage& st) {
  json j = st.spec;
  j.erase("name");
  j.erase("bisection");
  return j;
}

// emulsion-md-dt-after.json measures what the larger relaxation step changes, so it must
// relax table1-damped-md.json's packings: the same compressions and stages, and a cap that
// spans the same simulated time, dt_after steps at dt_fraction 0.1 and the rest at the
// larger step.
TEST(StudyValidation, SwitchedEmulsionStudyRelaxesTheDampedMdPackings) {
  const auto dir = test::source_dir() / "studies" / "zhang-makse-2005";
  const Study md = load_study(dir / "table1-damped-md.json");
  const Study switched = load_study(dir / "emulsion-md-dt-after.json");
  auto compressions = [](const Study& s) {
    return specs_without(s, "phi_c_emulsion", {"protocol.relax"});
  };
  ASSERT_EQ(compressions(switched).size(), 2u);
  EXPECT_EQ(compressions(switched), compressions(md));
  for (const char* stage : {"phi_c_emulsion", "scaling_emulsion"}) {
    json a = stage_body(stage_named(switched, stage)), b = stage_body(stage_named(md, stage));
    a.erase("cases"), b.erase("cases");  // compared above
    EXPECT_EQ(a, b) << stage;
  }
  // The cap in units of t_ref: the compression's step (the job default 0.1 where a case
  // does not set it) for dt_after steps, then relax.dt_fraction's.
  auto cap_time = [](const json& spec) {
    const json& relax = spec["protocol"]["relax"];
    const double step = spec["protocol"].value("dt_fraction", 0.1);
    const double cap = relax["max_steps"], after = relax.value("dt_after", 0.0);
    return after * step + (cap - after) * relax.value("dt_fraction", step);
  };
  const auto md_histories = stage_named(md, "phi_c_emulsion").combinations;
  const auto switched_histories = stage_named(switched, "phi_c_emulsion").combinations;
  ASSERT_EQ(switched_histories.size(), md_histories.size());
  for (std::size_t h = 0; h < md_histories.size(); ++h) {
    const json a = make_history(switched, switched_histories[h]).spec;
    const json b = make_history(md, md_histories[h]).spec;
    EXPECT_GT(a["protocol"]["relax"]["dt_after"].get<double>(), 0) << h;
    EXPECT_DOUBLE_EQ(cap_time(a), cap_time(b)) << h;
  }
}

// The paper's granular studies at N = 10000 say they share every job with table1.json: the
// same history specs, and bisection and scaling stages that ask for the same probes and points.
TEST(StudyValidation, GranularStudiesAreTable1sRows) {
  const auto dir = test::source_dir() / "studies" / "zhang-makse-2005";
  const Study table = load_study(dir / "table1.json");
  for (const auto& [file, suffix] :
       {std::pair{"granular-mu0.3.json", "mu0.3"}, std::pair{"granular-mu-inf.json", "muinf"}}) {
    const Study s = load_study(dir / file);
    EXPECT_EQ(s.seed, table.seed) << file;
    EXPECT_EQ(s.base, table.base) << file;
    EXPECT_EQ(specs_without_method(s, "phi_c"),
              specs_without_method(table, std::string("phi_c_") + suffix))
        << file;
    EXPECT_EQ(stage_body(stage_named(s, "phi_c")),
              stage_body(stage_named(table, std::string("phi_c_") + suffix)))
        << file;
    EXPECT_EQ(stage_body(stage_named(s, "scaling")),
              stage_body(stage_named(table, std::string("scaling_") + suffix)))
        << file;
  }
  // The three-seed file pins, among its seeds, the one table1.json derives for each rate.
  const Study seeds = load_study(dir / "granular-mu0.3-seeds.json");
  const auto three = specs_without_method(seeds, "phi_c");
  EXPECT_EQ(three.size(), 12u);
  for (const std::string& spec : specs_without_method(table, "phi_c_mu0.3"))
    EXPECT_EQ(three.count(spec), 1u) << spec;
  EXPECT_EQ(stage_body(stage_named(seeds, "scaling")),
            stage_body(stage_named(table, "scaling_mu0.3")));
}

// The N = 1500 granular studies are twins of the paper's: each history compresses and relaxes
// as its N = 10000 one does (rate, time steps, overlap limit, the relaxation's step switch),
// so that what the small study shows in minutes holds for the paper's size. Only the size,
// the seeds and the small studies' relaxation cap differ.
TEST(StudyValidation, SmallGranularStudiesAreTwinsOfThePapers) {
  const auto dir = test::source_dir() / "studies" / "zhang-makse-2005";
  for (const auto& [small_file, big_file] :
       {std::pair{"granular-mu0.3-small.json", "granular-mu0.3.json"},
        std::pair{"granular-mu-inf-small.json", "granular-mu-inf.json"}}) {
    auto twin = [](const Study& s) {
      return specs_without(s, "phi_c", {"scene.n", "scene.seed", "protocol.relax.max_steps"});
    };
    const auto small = twin(load_study(dir / small_file));
    EXPECT_FALSE(small.empty()) << small_file;
    EXPECT_EQ(small, twin(load_study(dir / big_file))) << small_file << " against " << big_file;
  }
}

// table1-seeds.json is table1.json with two more seeds per row: every history table1.json runs,
// each once more at seeds 1 and 2, under the same stages, so that run into table1.json's
// database (or granular-mu0.3-seeds.json's) it computes only the new seeds.
TEST(StudyValidation, TableOfSeedsIsTable1AtThreeSeeds) {
  const auto dir = test::source_dir() / "studies" / "zhang-makse-2005";
  const Study table = load_study(dir / "table1.json");
  const Study seeds = load_study(dir / "table1-seeds.json");
  EXPECT_EQ(seeds.seed, table.seed);
  EXPECT_EQ(seeds.base, table.base);
  ASSERT_EQ(seeds.stages.size(), table.stages.size());
  for (std::size_t i = 0; i < table.stages.size(); ++i) {
    const Stage& want = table.stages[i];
    const Stage& got = seeds.stages[i];
    EXPECT_EQ(got.name, want.name);
    json want_body = want.spec, got_body = got.spec;
    for (json* j : {&want_body, &got_body}) {
      j->erase("cases");
      j->erase("axes");
    }
    EXPECT_EQ(got_body, want_body) << want.name;
    if (want.kind != "bisection") continue;
    std::multiset<std::string> expected;
    for (const json& combo : want.combinations) {
      json spec = make_history(table, combo).spec;
      expected.insert(spec.dump());
      for (int seed : {1, 2}) {
        set_dotted(spec, "scene.seed", seed);
        expected.insert(spec.dump());
      }
    }
    std::multiset<std::string> have;
    for (const json& combo : got.combinations) have.insert(make_history(seeds, combo).spec.dump());
    EXPECT_EQ(have, expected) << want.name;
  }
  EXPECT_EQ(specs_without_method(seeds, "phi_c_mu0.3"),
            specs_without_method(load_study(dir / "granular-mu0.3-seeds.json"), "phi_c"));
}

TEST(StudyValidation, SlurmOptions) {
  json s = valid();
  s["execution"]["slurm"] = {{"partition", "short"}, {"time_limit", "2:00:00"},
                             {"cpus_per_task", 4},   {"sbatch_args", {"--account=phys"}},
                             {"array_limit", 10},    {"signal_lead_s", 300}};
  Study st = parse_study(s);
  EXPECT_EQ(st.execution.slurm.partition, "short");
  EXPECT_EQ(st.execution.slurm.cpus_per_task, 4);
  EXPECT_EQ(st.execution.slurm.sbatch_args, std::vector<std::string>{"--account=phys"});
  EXPECT_EQ(st.execution.slurm.array_limit, 10);
  s["execution"]["slurm"] = {{"time_limit", "two hours"}};
  expect_problem(s, {"execution.slurm.time_limit", "two hours"});
  s["execution"]["slurm"] = {{"time_limit", "1"}, {"signal_lead_s", 90}};
  expect_problem(s, {"execution.slurm.signal_lead_s", "90", "below the time limit (60 s)"});
  s["execution"]["slurm"] = {{"queue", "short"}};
  expect_problem(s, {"execution.slurm.queue", "unknown field"});
  s["execution"]["slurm"] = {{"sbatch_args", {"--exclusive", 3}}};
  expect_problem(s, {"execution.slurm.sbatch_args[1]", "must be a string"});
}

TEST(StudyValidation, SeedsIsTheSeedAxisWrittenShort) {
  json s = valid();
  s["stages"][1]["seeds"] = 3;
  s["stages"][1]["axes"] = {{"protocol.rate", {0.01, 0.1}}};
  Study st = parse_study(s);
  ASSERT_EQ(st.stages[1].combinations.size(), 6u);
  EXPECT_EQ(st.stages[1].combinations[0], json({{"protocol.rate", 0.01}, {"scene.seed", 1}}));
  EXPECT_EQ(st.stages[1].combinations[5], json({{"protocol.rate", 0.1}, {"scene.seed", 3}}));
  // The same histories as the axis written out, so the same jobs.
  json t = valid();
  t["stages"][1]["axes"] = {{"protocol.rate", {0.01, 0.1}}, {"scene.seed", {1, 2, 3}}};
  EXPECT_EQ(parse_study(t).stages[1].combinations, st.stages[1].combinations);
}

TEST(StudyValidation, SeedsAndASeedAxisClash) {
  json s = valid();
  s["stages"][1]["seeds"] = 2;
  s["stages"][1]["axes"] = {{"scene.seed", {1, 2}}};
  expect_problem(s, {"stages[1].seeds", "scene.seed axis"});
  json z = valid();
  z["stages"][1]["seeds"] = 0;
  expect_problem(z, {"stages[1].seeds"});
}

TEST(StudyValidation, UnknownTopLevelKey) {
  json s = valid();
  s["stagez"] = 1;
  expect_problem(s, {"stagez", "unknown field"});
}

TEST(StudyValidation, UnknownStageKey) {
  json s = valid();
  s["stages"][1]["tolerence"] = 0.01;
  expect_problem(s, {"stages[1].tolerence", "0.01", "unknown field"});
}

TEST(StudyValidation, WrongType) {
  json s = valid();
  s["stages"][1]["lo"] = "0.55";
  expect_problem(s, {"stages[1].lo", "\"0.55\"", "must be a number"});
}

TEST(StudyValidation, CertainHorizonNeedsStopWhenCertain) {
  json s = valid();
  s["stages"][1]["certain_horizon"] = 3;
  expect_problem(s, {"stages[1].certain_horizon", "3", "\"stop_when_certain\": true"});
  s["stages"][1]["stop_when_certain"] = true;
  EXPECT_EQ(parse_study(s).stages[1].bisection.certain_horizon, 3);
  s["stages"][1]["certain_horizon"] = 0;
  expect_problem(s, {"stages[1].certain_horizon", "0"});
}

TEST(StudyValidation, WrongTypeForInteger) {
  json s = valid();
  s["stages"][1]["max_probes"] = 2.5;
  expect_problem(s, {"stages[1].max_probes", "2.5", "integer"});
}

TEST(StudyValidation, EmptyGridAxis) {
  json s = valid();
  s["stages"][0]["axes"]["protocol.phi"] = json::array();
  expect_problem(s, {"stages[0].axes.protocol.phi", "[]", "empty"});
}

TEST(StudyValidation, GridWithoutAxes) {
  json s = valid();
  s["stages"][0].erase("axes");
  expect_problem(s, {"stages[0]", "grid needs axes"});
}

TEST(StudyValidation, EmptyCases) {
  json s = valid();
  s["stages"][0]["cases"] = json::array();
  expect_problem(s, {"stages[0].cases", "empty"});
}

TEST(StudyValidation, LoNotBelowHi) {
  json s = valid();
  s["stages"][1]["lo"] = 0.7;
  expect_problem(s, {"stages[1].lo", "0.7", "less than hi"});
}

TEST(StudyValidation, ToleranceNotPositive) {
  json s = valid();
  s["stages"][1]["tolerance"] = 0;
  expect_problem(s, {"stages[1].tolerance", "0", "(0, inf)"});
  s["stages"][1]["tolerance"] = -1e-3;
  expect_problem(s, {"stages[1].tolerance", "-0.001", "(0, inf)"});
}

TEST(StudyValidation, MissingRequiredField) {
  json s = valid();
  s["stages"][1].erase("hi");
  expect_problem(s, {"stages[1].hi", "is required"});
}

TEST(StudyValidation, UnknownStageKind) {
  json s = valid();
  s["stages"][0]["kind"] = "sweep";
  expect_problem(s, {"stages[0].kind", "\"sweep\"", "unknown stage kind"});
}

TEST(StudyValidation, NotAJobField) {
  json s = valid();
  s["stages"][0]["axes"]["rate"] = json::array({1, 2});
  expect_problem(s, {"stages[0].axes.rate", "not a job field"});
}

TEST(StudyValidation, DuplicateStageName) {
  json s = valid();
  s["stages"].push_back(s["stages"][0]);
  expect_problem(s, {"stages[3].name", "\"g\"", "duplicate"});
}

TEST(StudyValidation, ScalingNamesMissingBisection) {
  json s = valid();
  s["stages"][2]["bisection"] = "nope";
  expect_problem(s, {"stages[2].bisection", "\"nope\"", "no stage"});
}

TEST(StudyValidation, ScalingNamesNonBisection) {
  json s = valid();
  s["stages"][2]["bisection"] = "g";
  expect_problem(s, {"stages[2].bisection", "\"g\"", "not a bisection"});
}

TEST(StudyValidation, PhiAsBisectionAxis) {
  json s = valid();
  s["stages"][1]["axes"] = {{"protocol.phi", {0.6}}};
  expect_problem(s, {"stages[1]", "protocol.phi"});
}

TEST(StudyValidation, BadDphiRange) {
  json s = valid();
  s["stages"][2]["dphi"]["min"] = 0.2;
  expect_problem(s, {"stages[2].dphi.min", "0.2", "less than max"});
}

TEST(StudyValidation, StagesEmpty) {
  json s = valid();
  s["stages"] = json::array();
  expect_problem(s, {"stages", "[]", "empty"});
}

TEST(StudyValidation, AllProblemsReportedAtOnce) {
  json s = valid();
  s["stages"][1]["lo"] = 0.9;
  s["stages"][1]["tolerance"] = -1;
  s["bogus"] = true;
  try {
    parse_study(s);
    FAIL();
  } catch (const StudyError& e) {
    EXPECT_EQ(e.problems().size(), 3u) << e.what();  // bogus, lo >= hi, tolerance
  }
}

}  // namespace
}  // namespace jamlab::orch
