#include "study/study_parser.hpp"

#include <fmt/format.h>

#include <cmath>
#include <fstream>
#include <limits>
#include <set>

#include "contract/json_fields.hpp"
#include "study/slurm_settings.hpp"
#include "util/canonical_json.hpp"

namespace jamlab::orch {
namespace {

using nlohmann::json;

constexpr long long kNoMax = std::numeric_limits<long long>::max();

// A required string that must say something: a blank stage name or bisection reference is as
// useless as a missing one.
std::optional<std::string> name_field(JsonFields& f, const std::string& key,
                                      const std::string& what) {
  if (f.raw(key).is_null()) {
    f.problem(key, "is required (" + what + ")");
    return std::nullopt;
  }
  auto v = f.maybe_text(key);
  if (v && v->empty()) f.problem(key, "must not be empty");
  return v && !v->empty() ? v : std::nullopt;
}

// Axes and cases set job fields by dotted path; anything else would be silently ignored.
void check_job_path(JsonFields& f, const std::string& field) {
  static const std::set<std::string> roots = {"scene", "protocol", "measure"};
  const auto dot = field.find('.');
  const bool ok = dot != std::string::npos && roots.count(field.substr(0, dot)) &&
                  field.back() != '.' && field.find("..") == std::string::npos;
  if (!ok)
    f.problem(field, "not a job field; expected a dotted path under scene., protocol. or measure.");
}

// The cases as written, one combination each; {json::object()} when there are none.
std::vector<json> case_combinations(JsonFields& stage, bool& any) {
  if (stage.raw("cases").is_null()) return {json::object()};
  if (stage.raw("cases").is_array() && stage.raw("cases").empty()) {
    stage.problem("cases", "empty: a stage with no cases runs nothing, got []");
    return {json::object()};
  }
  std::vector<JsonFields> cases = stage.object_list("cases");
  if (!stage.raw("cases").is_array()) return {json::object()};
  any = true;
  std::vector<json> combos;
  for (JsonFields& c : cases) {
    for (auto it = c.value().begin(); it != c.value().end(); ++it) check_job_path(c, it.key());
    combos.push_back(c.value());
  }
  return combos;
}

// `combos` times each axis in key order, the last axis fastest.
void multiply_axes(JsonFields& stage, std::vector<json>& combos, bool& any) {
  if (stage.raw("axes").is_null()) return;
  JsonFields axes = stage.object("axes");
  if (!stage.raw("axes").is_object()) return;
  if (axes.value().empty()) {
    stage.problem("axes", "empty: give at least one axis, got {}");
    return;
  }
  any = true;
  for (auto it = axes.value().begin(); it != axes.value().end(); ++it) {
    check_job_path(axes, it.key());
    if (!it.value().is_array() || it.value().empty()) {
      axes.problem(it.key(),
                   std::string(it.value().is_array() ? "empty axis: the grid would have no points"
                                                     : "must be a list of values") +
                       ", got " + describe(it.value()));
      continue;
    }
    std::vector<json> next;
    for (const auto& base : combos)
      for (const auto& v : it.value()) {
        json o = base;
        o[it.key()] = v;
        next.push_back(o);
      }
    combos = std::move(next);
  }
}

// `seeds: K` is the seed axis [1, ..., K] written short: K independent random starts per
// history, which the report averages into phi_c +- its error (docs/statistics.md).
void multiply_seeds(JsonFields& stage, std::vector<json>& combos, bool& any) {
  const auto k = stage.maybe_integer("seeds", 1, kNoMax);
  if (!k) return;
  for (const auto& o : combos)
    if (o.contains("scene.seed")) {
      stage.problem("seeds",
                    "a scene.seed axis or case sets the seed already; give one or the "
                    "other, got " +
                        describe(stage.raw("seeds")));
      return;
    }
  any = true;
  std::vector<json> next;
  for (const auto& base : combos)
    for (std::int64_t seed = 1; seed <= *k; ++seed) {
      json o = base;
      o["scene.seed"] = seed;
      next.push_back(o);
    }
  combos = std::move(next);
}

// cases x axes x seeds, in the order written.
std::vector<json> combinations(JsonFields& stage, bool& any) {
  any = false;
  std::vector<json> combos = case_combinations(stage, any);
  multiply_axes(stage, combos, any);
  multiply_seeds(stage, combos, any);
  return combos;
}

std::vector<double> log_spaced(double min, double max, int count) {
  std::vector<double> v;
  if (count == 1) return {min};
  for (int i = 0; i < count; ++i)
    v.push_back(std::exp(std::log(min) + (std::log(max) - std::log(min)) * i / (count - 1)));
  return v;
}

// execution.slurm: how `--executor slurm` submits (docs/orchestrator.md, Slurm).
void parse_slurm(JsonFields f, SlurmSettings& out) {
  if (auto v = f.maybe_text("partition")) {
    if (v->empty()) f.problem("partition", "must not be empty (leave it out for the default)");
    out.partition = *v;
  }
  if (auto v = f.maybe_text("time_limit")) {
    try {
      parse_slurm_time_s(*v);
      out.time_limit = *v;
    } catch (const std::invalid_argument& e) {
      f.problem("time_limit", std::string(e.what()) + ", got " + describe(*v));
    }
  }
  if (auto v = f.maybe_integer("cpus_per_task", 1, kNoMax))
    out.cpus_per_task = static_cast<int>(*v);
  if (auto v = f.maybe_integer("array_limit", 0, kNoMax)) out.array_limit = static_cast<int>(*v);
  // sbatch --signal takes at most 0xffff seconds.
  if (auto v = f.maybe_integer("signal_lead_s", 0, 65535)) out.signal_lead_s = static_cast<int>(*v);
  if (f.has("sbatch_args")) out.sbatch_args = f.text_list("sbatch_args");
  if (!out.time_limit.empty() && out.signal_lead_s > 0) {
    const double limit = parse_slurm_time_s(out.time_limit);
    if (out.signal_lead_s >= limit)
      f.problem("signal_lead_s",
                fmt::format("must be below the time limit ({:.0f} s): the worker would be told "
                            "to stop as soon as it starts, got {}",
                            limit, out.signal_lead_s));
  }
  f.finish();
}

void parse_base(JsonFields& root, Study& s) {
  if (root.raw("base").is_null()) {
    root.problem("base",
                 "is required (the job every stage starts from: {\"scene\": ..., \"protocol\": "
                 "...})");
    return;
  }
  JsonFields base = root.object("base");
  if (!root.raw("base").is_object()) return;
  for (const char* k : {"scene", "protocol"})
    if (base.raw(k).is_null()) base.problem(k, "is required (an object)");
  for (const char* k : {"scene", "protocol", "measure"}) {
    JsonFields part = base.object(k);
    if (std::string(k) == "protocol" && part.has("phi") && !part.raw("phi").is_number())
      part.problem("phi", "must be a number, got " + describe(part.raw("phi")));
  }
  base.finish();
  s.base = root.raw("base");
}

void parse_execution(JsonFields f, Execution& x) {
  if (auto v = f.maybe_integer("threads_per_worker", 1, kNoMax))
    x.threads_per_worker = static_cast<int>(*v);
  if (auto v = f.maybe_integer("max_attempts", 1, kNoMax)) x.max_attempts = static_cast<int>(*v);
  if (auto v = f.maybe_number("timeout_s", Range::positive())) x.timeout_s = *v;
  // 0: no hang detection.
  if (auto v = f.maybe_number("hang_s", Range::at_least(0))) x.hang_s = *v;
  if (f.has("slurm")) parse_slurm(f.object("slurm"), x.slurm);
  f.finish();
}

void parse_grid(JsonFields& st, Stage& stage) {
  bool any = false;
  stage.combinations = combinations(st, any);
  if (!any && st.raw("axes").is_null() && st.raw("cases").is_null())
    st.problem_here("a grid needs axes or cases (an empty grid runs nothing)");
  if (auto v = st.maybe_integer("replicas", 1, kNoMax)) stage.grid.replicas = static_cast<int>(*v);
}

// lo and hi: a bracket inside (0, 1), lo below hi.
void parse_bracket(JsonFields& st, BisectionStage& b) {
  if (st.raw("lo").is_null()) st.problem("lo", "is required (a number)");
  if (st.raw("hi").is_null()) st.problem("hi", "is required (a number)");
  const auto lo = st.maybe_number("lo", Range{}), hi = st.maybe_number("hi", Range{});
  if (!lo || !hi) return;
  b.lo = *lo, b.hi = *hi;
  if (*lo >= *hi)
    st.problem("lo", fmt::format("must be less than hi ({}), got {}", *hi, describe(*lo)));
  if (*lo <= 0 || *hi >= 1)
    st.problem_here(fmt::format("bracket [{}, {}] must lie inside (0, 1)", *lo, *hi));
}

void parse_bisection(JsonFields& st, Stage& stage) {
  bool any = false;
  stage.combinations = combinations(st, any);
  for (const auto& combo : stage.combinations)
    if (combo.contains("protocol.phi")) {
      st.problem_here("protocol.phi is what a bisection searches; it cannot be an axis or case");
      break;
    }
  auto& b = stage.bisection;
  parse_bracket(st, b);
  b.tolerance = st.number("tolerance", std::nullopt, Range::positive());
  if (auto v = st.maybe_integer("max_probes", 1, kNoMax)) b.max_probes = static_cast<int>(*v);
  if (auto v = st.maybe_integer("probes_per_round", 1, kNoMax))
    b.probes_per_round = static_cast<int>(*v);
  b.verify_bracket = st.boolean("verify_bracket", b.verify_bracket);
  b.branching = st.boolean("branching", b.branching);
  b.branch_lo = st.boolean("branch_lo", b.branch_lo);
  b.stop_when_certain = st.boolean("stop_when_certain", b.stop_when_certain);
  if (auto v = st.maybe_integer("certain_horizon", 1, 100)) {
    b.certain_horizon = static_cast<int>(*v);
    if (!b.stop_when_certain)
      st.problem("certain_horizon", describe(*v) +
                                        " extends stop_when_certain's rules, so it needs "
                                        "\"stop_when_certain\": true");
  }
  if (b.branch_lo && !(b.branching && b.verify_bracket))
    st.problem("branch_lo",
               "needs branching and verify_bracket (it branches the verify round's "
               "lo probe from the trunk), got true");
  if (b.verify_bracket && b.max_probes < 2)
    st.problem("max_probes", "must be at least 2 when verify_bracket probes lo and hi, got " +
                                 describe(b.max_probes));
  if (st.has("jammed")) {
    JsonFields jammed = st.object("jammed");
    if (auto v = jammed.maybe_number("pressure_above", Range::at_least(0)))
      b.jammed.pressure_above = *v;
    jammed.finish();
  }
}

// dphi: a list of offsets above phi_c, or {"min", "max", "count"} for log-spaced ones.
void parse_dphi(JsonFields& st, ScalingStage& sc) {
  if (st.raw("dphi").is_null()) {
    st.problem("dphi", "is required ({\"min\", \"max\", \"count\"} or a list of numbers)");
  } else if (st.raw("dphi").is_array()) {
    if (st.raw("dphi").empty()) st.problem("dphi", "empty: no packings to fit, got []");
    sc.dphi = st.number_list("dphi", Range::positive());
  } else {
    const std::size_t before = st.problems().size();
    JsonFields d = st.object("dphi");
    const auto mn = d.number("min", std::nullopt, Range::positive());
    const auto mx = d.number("max", std::nullopt, Range::positive());
    const auto n = d.integer("count", std::nullopt, 1, kNoMax);
    d.finish();
    if (d.problems().size() != before) return;
    if (mn >= mx) d.problem("min", fmt::format("must be less than max ({}), got {}", mx, mn));
    if (mn < mx) sc.dphi = log_spaced(mn, mx, static_cast<int>(n));
  }
}

void parse_scaling(JsonFields& st, Stage& stage) {
  auto& sc = stage.scaling;
  if (auto v = name_field(st, "bisection", "the bisection stage whose phi_c it starts from"))
    sc.bisection = *v;
  if (auto v = st.maybe_integer("min_points", 3, kNoMax)) sc.min_points = static_cast<int>(*v);
  parse_dphi(st, sc);
  if (!sc.dphi.empty() && static_cast<int>(sc.dphi.size()) < sc.min_points)
    st.problem("dphi", fmt::format("gives {} points, fewer than min_points ({})", sc.dphi.size(),
                                   sc.min_points));
}

// One stage, or none when its kind is missing or unknown (the problem is recorded).
std::optional<Stage> parse_stage(JsonFields& st, std::size_t i, std::set<std::string>& names) {
  Stage stage;
  stage.index = static_cast<int>(i);
  stage.spec = st.value();
  if (auto v = name_field(st, "name", "a name the study refers to the stage by")) {
    stage.name = *v;
    if (!names.insert(*v).second) st.problem("name", "duplicate stage name, got " + describe(*v));
  }
  auto kind = name_field(st, "kind", "grid, bisection or scaling");
  if (!kind) return std::nullopt;
  stage.kind = *kind;
  if (stage.kind == "grid") {
    parse_grid(st, stage);
  } else if (stage.kind == "bisection") {
    parse_bisection(st, stage);
  } else if (stage.kind == "scaling") {
    parse_scaling(st, stage);
  } else {
    st.problem("kind", "unknown stage kind (grid, bisection or scaling), got " + describe(*kind));
    return std::nullopt;
  }
  st.finish();
  return stage;
}

void parse_stages(JsonFields& root, Study& s) {
  std::set<std::string> names;
  const json& stages = root.raw("stages");
  if (stages.is_null()) {
    root.problem("stages", "is required (an array of grid, bisection and scaling stages)");
  } else if (stages.is_array() && stages.empty()) {
    root.problem("stages", "empty: the study would run nothing, got []");
  } else {
    std::vector<JsonFields> list = root.object_list("stages");
    if (!stages.is_array()) return;
    for (std::size_t i = 0, k = 0; i < stages.size(); ++i) {
      if (!stages[i].is_object()) continue;  // object_list recorded it
      if (auto stage = parse_stage(list[k++], i, names)) s.stages.push_back(std::move(*stage));
    }
  }
}

// References between stages, once all names are known.
void check_references(JsonFields& root, const Study& s) {
  for (const auto& st : s.stages) {
    if (st.kind != "scaling" || st.scaling.bisection.empty()) continue;
    const Stage* b = s.stage(st.scaling.bisection);
    const std::string key = fmt::format("stages[{}].bisection", st.index);
    if (!b)
      root.problem(key, "no stage of that name, got " + describe(st.scaling.bisection));
    else if (b->kind != "bisection")
      root.problem(key, "is a " + b->kind + " stage, not a bisection, got " +
                            describe(st.scaling.bisection));
  }
}

}  // namespace

Study parse_study(const json& j) {
  if (!j.is_object()) throw StudyError({"(root): expected a JSON object"});
  JsonFields root(j, "", "study");
  Study s;
  if (auto v = name_field(root, "name", "the study's name")) s.name = *v;
  if (auto v = root.maybe_integer("seed", 0, kNoMax)) s.seed = *v;
  root.raw("description");
  parse_base(root, s);
  if (root.has("execution")) parse_execution(root.object("execution"), s.execution);
  parse_stages(root, s);
  check_references(root, s);
  root.finish();
  if (!root.ok()) throw StudyError(root.messages());
  s.spec = j;
  // The description is prose: editing it does not make a different study.
  json content = j;
  content.erase("description");
  s.content_hash = canonical_hash(content);
  return s;
}

Study load_study(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) throw StudyError({fmt::format("{}: cannot open the study file", file.string())});
  json j;
  try {
    j = json::parse(in);
  } catch (const json::exception& e) {  // parse_error, or out_of_range for 1e999
    throw StudyError({fmt::format("{}: not valid JSON: {}", file.string(), e.what())});
  }
  return parse_study(j);
}

}  // namespace jamlab::orch
