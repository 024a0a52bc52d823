#include "study/study_parser.hpp"

#include <fmt/format.h>

#include <cmath>
#include <fstream>
#include <set>

#include "study/slurm_settings.hpp"
#include "util/canonical_json.hpp"
#include "util/json_path.hpp"

namespace jamlab::orch {
namespace {

using nlohmann::json;

// Collects problems instead of throwing at the first, so the user sees them all.
class Checker {
 public:
  void fail(const std::string& path, const json& value, const std::string& problem) {
    problems.push_back(fmt::format("{}: {}: {}", path, show_value(value), problem));
  }
  void fail(const std::string& path, const std::string& problem) {
    problems.push_back(fmt::format("{}: {}", path, problem));
  }

  void keys(const json& obj, const std::string& path, const std::set<std::string>& known) {
    for (auto it = obj.begin(); it != obj.end(); ++it)
      if (!known.count(it.key())) {
        std::string list;
        for (const auto& k : known) list += (list.empty() ? "" : ", ") + k;
        fail(join(path, it.key()), it.value(), "unknown key (known here: " + list + ")");
      }
  }

  static std::string join(const std::string& path, const std::string& key) {
    return path.empty() ? key : path + "." + key;
  }

  bool object(const json& v, const std::string& path) {
    if (v.is_object()) return true;
    fail(path, v, "expected an object");
    return false;
  }

  std::optional<double> number(const json& obj, const std::string& path, const std::string& key,
                               bool required) {
    if (!obj.contains(key)) {
      if (required) fail(join(path, key), "missing (a number is required)");
      return std::nullopt;
    }
    const json& v = obj[key];
    if (!v.is_number() || !std::isfinite(v.get<double>())) {
      fail(join(path, key), v, "expected a number");
      return std::nullopt;
    }
    return v.get<double>();
  }

  std::optional<std::int64_t> integer(const json& obj, const std::string& path,
                                      const std::string& key, bool required, std::int64_t min) {
    if (!obj.contains(key)) {
      if (required) fail(join(path, key), "missing (an integer is required)");
      return std::nullopt;
    }
    const json& v = obj[key];
    json c = canonicalize(v);
    if (!c.is_number_integer()) {
      fail(join(path, key), v, "expected an integer");
      return std::nullopt;
    }
    if (c.get<std::int64_t>() < min) {
      fail(join(path, key), v, fmt::format("must be at least {}", min));
      return std::nullopt;
    }
    return c.get<std::int64_t>();
  }

  std::optional<std::string> string(const json& obj, const std::string& path,
                                    const std::string& key, bool required) {
    if (!obj.contains(key)) {
      if (required) fail(join(path, key), "missing (a string is required)");
      return std::nullopt;
    }
    const json& v = obj[key];
    if (!v.is_string() || v.get<std::string>().empty()) {
      fail(join(path, key), v, "expected a non-empty string");
      return std::nullopt;
    }
    return v.get<std::string>();
  }

  bool job_path(const std::string& field, const std::string& path) {
    static const std::set<std::string> roots = {"scene", "protocol", "measure"};
    auto dot = field.find('.');
    std::string root = field.substr(0, dot);
    bool ok = dot != std::string::npos && roots.count(root) && field.back() != '.' &&
              field.find("..") == std::string::npos;
    if (!ok)
      fail(path, json(field),
           "not a job field; expected a dotted path under scene., protocol. or measure.");
    return ok;
  }

  std::vector<std::string> problems;
};

// cases x axes, in the order written (axes in key order, last axis fastest).
std::vector<json> combinations(Checker& c, const json& stage, const std::string& path, bool& any) {
  std::vector<json> combos = {json::object()};
  any = false;
  if (stage.contains("cases")) {
    const json& cases = stage["cases"];
    std::string cp = path + ".cases";
    if (!cases.is_array()) {
      c.fail(cp, cases, "expected an array of objects");
    } else if (cases.empty()) {
      c.fail(cp, cases, "empty: a stage with no cases runs nothing");
    } else {
      any = true;
      combos.clear();
      for (std::size_t i = 0; i < cases.size(); ++i) {
        std::string ip = fmt::format("{}[{}]", cp, i);
        if (!c.object(cases[i], ip)) continue;
        for (auto it = cases[i].begin(); it != cases[i].end(); ++it)
          c.job_path(it.key(), ip + "." + it.key());
        combos.push_back(cases[i]);
      }
    }
  }
  if (stage.contains("axes")) {
    const json& axes = stage["axes"];
    std::string ap = path + ".axes";
    if (!axes.is_object()) {
      c.fail(ap, axes, "expected an object {\"job.field\": [values...]}");
    } else if (axes.empty()) {
      c.fail(ap, axes, "empty: give at least one axis");
    } else {
      any = true;
      for (auto it = axes.begin(); it != axes.end(); ++it) {
        std::string p = ap + "." + it.key();
        c.job_path(it.key(), p);
        if (!it.value().is_array()) {
          c.fail(p, it.value(), "expected an array of values");
          continue;
        }
        if (it.value().empty()) {
          c.fail(p, it.value(), "empty axis: the grid would have no points");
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
  }
  // `seeds: K` is the seed axis [1, ..., K] written short: K independent random starts per
  // history, which the report averages into phi_c +- its error (docs/statistics.md).
  if (stage.contains("seeds")) {
    if (auto k = c.integer(stage, path, "seeds", false, 1)) {
      bool clash = false;
      for (const auto& o : combos) clash = clash || o.contains("scene.seed");
      if (clash) {
        c.fail(path + ".seeds", stage["seeds"],
               "a scene.seed axis or case sets the seed already; give one or the other");
      } else {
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
    }
  }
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
void parse_slurm(Checker& c, const json& j, SlurmSettings& out) {
  const std::string p = "execution.slurm";
  c.keys(
      j, p,
      {"partition", "time_limit", "cpus_per_task", "sbatch_args", "array_limit", "signal_lead_s"});
  if (auto v = c.string(j, p, "partition", false)) out.partition = *v;
  if (auto v = c.string(j, p, "time_limit", false)) {
    try {
      parse_slurm_time_s(*v);
      out.time_limit = *v;
    } catch (const std::invalid_argument& e) {
      c.fail(p + ".time_limit", j["time_limit"], e.what());
    }
  }
  if (auto v = c.integer(j, p, "cpus_per_task", false, 1)) out.cpus_per_task = static_cast<int>(*v);
  if (auto v = c.integer(j, p, "array_limit", false, 0)) out.array_limit = static_cast<int>(*v);
  if (auto v = c.integer(j, p, "signal_lead_s", false, 0)) {
    if (*v > 65535)  // sbatch --signal takes at most 0xffff seconds
      c.fail(p + ".signal_lead_s", j["signal_lead_s"], "must be at most 65535 (sbatch --signal)");
    else
      out.signal_lead_s = static_cast<int>(*v);
  }
  if (j.contains("sbatch_args")) {
    const json& a = j["sbatch_args"];
    if (!a.is_array()) {
      c.fail(p + ".sbatch_args", a, "expected an array of strings");
    } else {
      for (std::size_t i = 0; i < a.size(); ++i) {
        if (a[i].is_string())
          out.sbatch_args.push_back(a[i].get<std::string>());
        else
          c.fail(fmt::format("{}.sbatch_args[{}]", p, i), a[i], "expected a string");
      }
    }
  }
  if (!out.time_limit.empty() && out.signal_lead_s > 0) {
    double limit = parse_slurm_time_s(out.time_limit);
    if (out.signal_lead_s >= limit)
      c.fail(p + ".signal_lead_s", j.value("signal_lead_s", json(out.signal_lead_s)),
             fmt::format("must be below the time limit ({:.0f} s): the worker would be told to "
                         "stop as soon as it starts",
                         limit));
  }
}

void parse_base(Checker& c, const json& j, Study& s) {
  if (!j.contains("base")) {
    c.fail("base",
           "missing (the job every stage starts from: {\"scene\": ..., \"protocol\": ...})");
  } else if (c.object(j["base"], "base")) {
    c.keys(j["base"], "base", {"scene", "protocol", "measure"});
    for (const char* k : {"scene", "protocol"})
      if (!j["base"].contains(k))
        c.fail(std::string("base.") + k, "missing (an object is required)");
    for (auto it = j["base"].begin(); it != j["base"].end(); ++it)
      c.object(it.value(), "base." + it.key());
    if (auto phi = get_dotted(j["base"], "protocol.phi"); phi && !phi->is_number())
      c.fail("base.protocol.phi", *phi, "expected a number");
    s.base = j["base"];
  }
}

void parse_execution(Checker& c, const json& e, Execution& x) {
  c.keys(e, "execution", {"threads_per_worker", "max_attempts", "timeout_s", "hang_s", "slurm"});
  if (auto v = c.integer(e, "execution", "threads_per_worker", false, 1))
    x.threads_per_worker = static_cast<int>(*v);
  if (auto v = c.integer(e, "execution", "max_attempts", false, 1))
    x.max_attempts = static_cast<int>(*v);
  if (auto v = c.number(e, "execution", "timeout_s", false)) {
    if (*v <= 0)
      c.fail("execution.timeout_s", e["timeout_s"], "must be > 0");
    else
      x.timeout_s = *v;
  }
  if (auto v = c.number(e, "execution", "hang_s", false)) {
    if (*v < 0)
      c.fail("execution.hang_s", e["hang_s"], "must be >= 0 (0: no hang detection)");
    else
      x.hang_s = *v;
  }
  if (e.contains("slurm") && c.object(e["slurm"], "execution.slurm"))
    parse_slurm(c, e["slurm"], x.slurm);
}

void parse_grid(Checker& c, const json& st, const std::string& p, Stage& stage) {
  bool any = false;
  c.keys(st, p, {"name", "kind", "axes", "cases", "seeds", "replicas"});
  stage.combinations = combinations(c, st, p, any);
  if (!any && !st.contains("axes") && !st.contains("cases"))
    c.fail(p, "a grid needs axes or cases (an empty grid runs nothing)");
  if (auto v = c.integer(st, p, "replicas", false, 1)) stage.grid.replicas = static_cast<int>(*v);
}

void parse_bisection(Checker& c, const json& st, const std::string& p, Stage& stage) {
  bool any = false;
  c.keys(st, p,
         {"name", "kind", "axes", "cases", "seeds", "lo", "hi", "tolerance", "max_probes",
          "probes_per_round", "verify_bracket", "branching", "stop_when_certain", "jammed"});
  stage.combinations = combinations(c, st, p, any);
  for (const auto& combo : stage.combinations)
    if (combo.contains("protocol.phi")) {
      c.fail(p, "protocol.phi is what a bisection searches; it cannot be an axis or case");
      break;
    }
  auto& b = stage.bisection;
  auto lo = c.number(st, p, "lo", true), hi = c.number(st, p, "hi", true);
  if (lo && hi) {
    b.lo = *lo, b.hi = *hi;
    if (*lo >= *hi) c.fail(p + ".lo", st["lo"], fmt::format("must be less than hi ({})", *hi));
    if (*lo <= 0 || *hi >= 1)
      c.fail(p, fmt::format("bracket [{}, {}] must lie inside (0, 1)", *lo, *hi));
  }
  if (auto t = c.number(st, p, "tolerance", true)) {
    if (*t <= 0)
      c.fail(p + ".tolerance", st["tolerance"], "must be > 0");
    else
      b.tolerance = *t;
  }
  if (auto v = c.integer(st, p, "max_probes", false, 1)) b.max_probes = static_cast<int>(*v);
  if (auto v = c.integer(st, p, "probes_per_round", false, 1))
    b.probes_per_round = static_cast<int>(*v);
  if (st.contains("verify_bracket")) {
    if (!st["verify_bracket"].is_boolean())
      c.fail(p + ".verify_bracket", st["verify_bracket"], "expected true or false");
    else
      b.verify_bracket = st["verify_bracket"].get<bool>();
  }
  if (st.contains("branching")) {
    if (!st["branching"].is_boolean())
      c.fail(p + ".branching", st["branching"], "expected true or false");
    else
      b.branching = st["branching"].get<bool>();
  }
  if (st.contains("stop_when_certain")) {
    if (!st["stop_when_certain"].is_boolean())
      c.fail(p + ".stop_when_certain", st["stop_when_certain"], "expected true or false");
    else
      b.stop_when_certain = st["stop_when_certain"].get<bool>();
  }
  if (b.verify_bracket && b.max_probes < 2)
    c.fail(p + ".max_probes", st.value("max_probes", json()),
           "must be at least 2 when verify_bracket probes lo and hi");
  if (st.contains("jammed") && c.object(st["jammed"], p + ".jammed")) {
    c.keys(st["jammed"], p + ".jammed", {"pressure_above"});
    if (auto v = c.number(st["jammed"], p + ".jammed", "pressure_above", false)) {
      if (*v < 0)
        c.fail(p + ".jammed.pressure_above", st["jammed"]["pressure_above"], "must be >= 0");
      b.jammed.pressure_above = *v;
    }
  }
}

void parse_scaling(Checker& c, const json& st, const std::string& p, Stage& stage) {
  c.keys(st, p, {"name", "kind", "bisection", "dphi", "min_points"});
  auto& sc = stage.scaling;
  if (auto v = c.string(st, p, "bisection", true)) sc.bisection = *v;
  if (auto v = c.integer(st, p, "min_points", false, 3)) sc.min_points = static_cast<int>(*v);
  if (!st.contains("dphi")) {
    c.fail(p + ".dphi", "missing ({\"min\", \"max\", \"count\"} or a list of numbers)");
  } else if (st["dphi"].is_array()) {
    if (st["dphi"].empty()) c.fail(p + ".dphi", st["dphi"], "empty: no packings to fit");
    for (std::size_t k = 0; k < st["dphi"].size(); ++k) {
      const json& v = st["dphi"][k];
      if (!v.is_number() || v.get<double>() <= 0)
        c.fail(fmt::format("{}.dphi[{}]", p, k), v, "expected a number > 0");
      else
        sc.dphi.push_back(v.get<double>());
    }
  } else if (c.object(st["dphi"], p + ".dphi")) {
    const json& d = st["dphi"];
    std::string dp = p + ".dphi";
    c.keys(d, dp, {"min", "max", "count"});
    auto mn = c.number(d, dp, "min", true), mx = c.number(d, dp, "max", true);
    auto n = c.integer(d, dp, "count", true, 1);
    if (mn && *mn <= 0) c.fail(dp + ".min", d["min"], "must be > 0 (log-spaced)");
    if (mn && mx && *mn >= *mx)
      c.fail(dp + ".min", d["min"], fmt::format("must be less than max ({})", *mx));
    if (mn && mx && n && *mn > 0 && *mn < *mx) sc.dphi = log_spaced(*mn, *mx, static_cast<int>(*n));
  }
  if (!sc.dphi.empty() && static_cast<int>(sc.dphi.size()) < sc.min_points)
    c.fail(
        p + ".dphi", st["dphi"],
        fmt::format("gives {} points, fewer than min_points ({})", sc.dphi.size(), sc.min_points));
}

// One stage, or none when its kind is missing or unknown (the problem is recorded).
std::optional<Stage> parse_stage(Checker& c, const json& st, std::size_t i,
                                 std::set<std::string>& names) {
  std::string p = fmt::format("stages[{}]", i);
  if (!c.object(st, p)) return std::nullopt;
  Stage stage;
  stage.index = static_cast<int>(i);
  stage.spec = st;
  if (auto v = c.string(st, p, "name", true)) {
    stage.name = *v;
    if (!names.insert(*v).second) c.fail(p + ".name", st["name"], "duplicate stage name");
  }
  auto kind = c.string(st, p, "kind", true);
  if (!kind) return std::nullopt;
  stage.kind = *kind;
  if (stage.kind == "grid") {
    parse_grid(c, st, p, stage);
  } else if (stage.kind == "bisection") {
    parse_bisection(c, st, p, stage);
  } else if (stage.kind == "scaling") {
    parse_scaling(c, st, p, stage);
  } else {
    c.fail(p + ".kind", st["kind"], "unknown stage kind (grid, bisection or scaling)");
    return std::nullopt;
  }
  return stage;
}

void parse_stages(Checker& c, const json& j, Study& s) {
  std::set<std::string> names;
  if (!j.contains("stages")) {
    c.fail("stages", "missing (an array of grid, bisection and scaling stages)");
  } else if (!j["stages"].is_array()) {
    c.fail("stages", j["stages"], "expected an array");
  } else if (j["stages"].empty()) {
    c.fail("stages", j["stages"], "empty: the study would run nothing");
  } else {
    for (std::size_t i = 0; i < j["stages"].size(); ++i)
      if (auto stage = parse_stage(c, j["stages"][i], i, names))
        s.stages.push_back(std::move(*stage));
  }
}

// References between stages, once all names are known.
void check_references(Checker& c, const Study& s) {
  for (std::size_t i = 0; i < s.stages.size(); ++i) {
    const auto& st = s.stages[i];
    if (st.kind != "scaling" || st.scaling.bisection.empty()) continue;
    const Stage* b = s.stage(st.scaling.bisection);
    std::string p = fmt::format("stages[{}].bisection", st.index);
    if (!b)
      c.fail(p, json(st.scaling.bisection), "no stage of that name");
    else if (b->kind != "bisection")
      c.fail(p, json(st.scaling.bisection), "is a " + b->kind + " stage, not a bisection");
  }
}

}  // namespace

Study parse_study(const json& j) {
  Checker c;
  Study s;
  if (!j.is_object()) throw StudyError({"(root): expected a JSON object"});
  c.keys(j, "", {"name", "description", "seed", "base", "execution", "stages"});
  if (auto v = c.string(j, "", "name", true)) s.name = *v;
  if (auto v = c.integer(j, "", "seed", false, 0)) s.seed = *v;
  parse_base(c, j, s);
  if (j.contains("execution") && c.object(j["execution"], "execution"))
    parse_execution(c, j["execution"], s.execution);
  parse_stages(c, j, s);
  check_references(c, s);
  if (!c.problems.empty()) throw StudyError(c.problems);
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
