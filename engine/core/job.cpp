#include "core/job.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>

#include "contract/json_fields.hpp"
#include "contract/worker_errors.hpp"
#include "core/scene_physics.hpp"

namespace jamlab {

using contract::RelaxMethod;
using contract::StartKind;

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kPhiMax = 0.74;  // above the densest sphere packing (0.7405) is impossible

struct Preset {
  const char* law;
  double radius, density, shear_modulus, poisson_ratio, friction, surface_tension;
};
// The paper's materials, Sec. III.A.
const Preset* find_preset(const std::string& name) {
  static const Preset glass{"hertz_mindlin", 1e-4, 2000, 29e9, 0.2, 0.3, 0};
  static const Preset droplets{"emulsion_nonlinear", 1e-6, 1000, 0, 0, 0, 9.8e-3};
  if (name == "glass_beads") return &glass;
  if (name == "silicone_droplets") return &droplets;
  return nullptr;
}

std::optional<double> preset_or(const Preset* p, double Preset::*field) {
  if (p) return p->*field;
  return std::nullopt;
}

SceneSpec parse_scene(JsonFields f) {
  SceneSpec s;
  s.material = f.choice("material", "", {"", "glass_beads", "silicone_droplets"});
  const Preset* pre = find_preset(s.material);
  const std::string law =
      f.choice("force_law", pre ? std::optional<std::string>(pre->law) : std::nullopt,
               {"hertz_mindlin", "emulsion_nonlinear", "emulsion_linear"});
  s.force_law = law == "hertz_mindlin"        ? ForceLawKind::kHertzMindlin
                : law == "emulsion_nonlinear" ? ForceLawKind::kEmulsionNonlinear
                                              : ForceLawKind::kEmulsionLinear;
  s.n = f.integer("n", std::nullopt, 1, 100'000'000);
  s.radius = f.number("radius", preset_or(pre, &Preset::radius), 0, kInf, true, true);
  s.density = f.number("density", preset_or(pre, &Preset::density), 0, kInf, true, true);
  if (s.force_law == ForceLawKind::kHertzMindlin) {
    s.shear_modulus =
        f.number("shear_modulus", preset_or(pre, &Preset::shear_modulus), 0, kInf, true, true);
    s.poisson_ratio =
        f.number("poisson_ratio", preset_or(pre, &Preset::poisson_ratio), -1, 0.5, true, true);
    s.friction = f.number_or_infinity("friction", preset_or(pre, &Preset::friction), 0);
  } else {
    s.surface_tension =
        f.number("surface_tension", preset_or(pre, &Preset::surface_tension), 0, kInf, true, true);
    if (f.has("friction")) {
      const double mu = f.number_or_infinity("friction", 0.0, 0);
      if (mu != 0)
        f.problem("friction", "emulsion droplets are frictionless (Sec. II.B); got " +
                                  describe(f.raw("friction")));
    }
  }
  JsonFields poly = f.object("polydispersity");
  s.polydispersity = poly.choice("kind", "none", {"none", "lognormal", "list"});
  if (s.polydispersity == "lognormal")
    s.polydispersity_width = poly.number("width", std::nullopt, 0, 1, true, false);
  if (s.polydispersity == "list") {
    s.radii = poly.number_list("radii", 0, kInf, true, true);
    if (s.radii.empty() && !poly.has_problem("radii"))
      poly.problem("radii", "must list at least one radius");
  }
  poly.finish();
  // Defaults derived from the scene's scales must be usable numbers; a scene whose scales
  // overflow them (say R = 1e294 m) is refused at the field that made it so. A scene with a
  // problem already has no scales worth checking.
  const double damping_default = f.ok() ? default_damping(s) : 0.0;
  const bool scales_ok =
      !f.ok() || (std::isfinite(damping_default) && std::isfinite(default_pressure_floor(s)) &&
                  std::isfinite(default_kinetic_floor(s)) && reference_time(s) > 0 &&
                  std::isfinite(reference_time(s)));
  if (!scales_ok)
    f.problem(f.has("radius") ? "radius" : "n",
              "the scene's time and pressure scales are not finite (radius " +
                  std::to_string(s.radius) + " m, density " + std::to_string(s.density) +
                  " kg/m^3): values out of physical range");
  s.damping = f.number("damping", damping_default, 0, kInf);
  s.rotational_damping = f.number("rotational_damping", 0.0, 0, kInf);
  s.seed =
      static_cast<std::uint64_t>(f.integer("seed", 1, 0, std::numeric_limits<long long>::max()));
  f.finish();
  return s;
}

StartSpec parse_start(JsonFields f, const std::string& base_dir) {
  StartSpec st;
  st.kind = f.enum_choice("kind", StartKind::random, contract::kStartKindNames);
  if (st.kind != StartKind::random) {
    st.path = f.text("path", std::nullopt);
    if (st.path.empty()) {
      if (f.raw("path").is_string()) f.problem("path", "must not be empty");
      f.finish();
      return st;
    }
    std::filesystem::path p(st.path);
    std::error_code ec;
    // Absolute, so that the resolved job reads the same file from any working directory.
    if (p.is_relative()) p = std::filesystem::absolute(std::filesystem::path(base_dir) / p, ec);
    st.path = p.lexically_normal().string();
    const bool found = !ec && std::filesystem::is_regular_file(st.path, ec) && !ec;
    if (!found)
      f.problem("path", "no such file " + describe(nlohmann::json(st.path)) +
                            (ec ? " (" + ec.message() + ")" : ""));
  }
  f.finish();
  return st;
}

ProtocolSpec parse_protocol(JsonFields f, const SceneSpec& scene, const std::string& base_dir) {
  ProtocolSpec p;
  p.kind = f.choice("kind", "compress_relax", {"compress_relax", "run"});
  p.start = parse_start(f.object("start"), base_dir);
  p.phi_start = f.number("phi_start", 0.2, 0, 0.3, true, false);
  p.dt_fraction = f.number("dt_fraction", 0.1, 0, 10, true, false);
  p.dt = f.number("dt", 0.0, 0, kInf, false, true);
  p.skin = f.number("skin", 0.1, 0, 2, true, false);
  p.log_every = f.integer("log_every", 1000, 1, std::numeric_limits<long long>::max());
  p.max_overlap_ratio = f.number("max_overlap_ratio", 0.1, 0, 0.5, true, false);
  p.checkpoint_end = f.boolean("checkpoint_end", false);
  if (p.kind == "compress_relax") {
    p.phi = f.number("phi", std::nullopt, 0, kPhiMax, true, true);
    p.rate = f.number("rate", std::nullopt, 0, kInf, true, true);
    p.rate_unit = parse_rate_unit(
        f.choice("rate_unit", rate_unit_name(RateUnit::kEdgeSpeed),
                 {rate_unit_name(RateUnit::kEdgeSpeed), rate_unit_name(RateUnit::kStrainRate),
                  rate_unit_name(RateUnit::kDimensionless)}));
    p.checkpoint_phi = f.number_list("checkpoint_phi", 0, kPhiMax, true, true);
    if (!f.has_problem("phi") && !f.has_problem("phi_start") && p.start.kind == StartKind::random &&
        p.phi <= p.phi_start)
      f.problem("phi", "target " + describe(f.raw("phi")) + " must exceed phi_start " +
                           std::to_string(p.phi_start));
    JsonFields r = f.object("relax");
    p.relax.window = r.integer("window", 20000, 1, 1'000'000'000);
    p.relax.tolerance = r.number("tolerance", 1e-3, 0, 1, true, false);
    p.relax.max_steps = r.integer("max_steps", 1'000'000, 0, 1'000'000'000'000);
    p.relax.pressure_floor = r.number("pressure_floor", default_pressure_floor(scene), 0, kInf);
    p.relax.kinetic_floor = r.number("kinetic_floor", default_kinetic_floor(scene), 0, kInf);
    p.relax.method = r.enum_choice("method", RelaxMethod::damped_md, contract::kRelaxMethodNames);
    if (p.relax.method == RelaxMethod::fire && scene.frictional())
      r.problem("method",
                "\"fire\" minimises an energy, which frictional (path-dependent) contacts "
                "do not have; use \"damped_md\" or friction 0");
    p.relax.force_tolerance = r.number("force_tolerance", 1e-6, 0, 1, true, false);
    p.relax.stop_on_creep = r.boolean("stop_on_creep", false);
    if (p.relax.stop_on_creep && p.relax.method == RelaxMethod::fire)
      r.problem("stop_on_creep",
                "true watches damped MD's pressure over relax.window; FIRE stops on its "
                "own criteria, so use \"damped_md\" or leave stop_on_creep false");
    p.relax.stop_when_certain = r.boolean("stop_when_certain", false);
    p.relax.certain_tolerance = r.number("certain_tolerance", 1e-2, 0, 1, true, false);
    p.relax.certain_horizon = static_cast<int>(r.integer("certain_horizon", 0, 0, 100));
    p.relax.dt_fraction = r.maybe_number("dt_fraction", Range{0, 10, true, false}).value_or(0);
    p.relax.dt_after = r.integer("dt_after", 0, 0, 1'000'000'000'000);
    if (p.relax.dt_after > 0 &&
        !(p.relax.dt_fraction > 0 && p.relax.method == RelaxMethod::damped_md))
      r.problem("dt_after",
                std::to_string(p.relax.dt_after) +
                    " delays the switch to relax.dt_fraction in damped MD; it needs "
                    "relax.dt_fraction set and method \"damped_md\" (FIRE adapts its own step)");
    if (p.relax.certain_horizon > 0 &&
        !(p.relax.stop_when_certain && p.relax.method == RelaxMethod::damped_md))
      r.problem("certain_horizon",
                std::to_string(p.relax.certain_horizon) +
                    " projects damped MD's falling pressure for stop_when_certain; it needs "
                    "stop_when_certain true and method \"damped_md\" (FIRE's pressure near "
                    "phi_c falls in jammed packings too)");
    r.finish();
  } else {
    p.steps = f.integer("steps", std::nullopt, 0, 1'000'000'000'000);
  }
  f.finish();
  return p;
}

}  // namespace

const char* force_law_name(ForceLawKind k) {
  switch (k) {
    case ForceLawKind::kHertzMindlin:
      return "hertz_mindlin";
    case ForceLawKind::kEmulsionNonlinear:
      return "emulsion_nonlinear";
    case ForceLawKind::kEmulsionLinear:
      return "emulsion_linear";
  }
  return "?";
}

JobSpec parse_job(const nlohmann::json& job, const std::string& base_dir) {
  check_depth(job, 16, "job");  // a job is at most four levels deep
  JsonFields top(job);
  JobSpec spec;
  spec.source = job;
  top.throw_if_failed();  // not an object: there are no fields to look for
  if (!top.has("scene")) top.problem("scene", "is required");
  if (!top.has("protocol")) top.problem("protocol", "is required");
  top.throw_if_failed();
  spec.scene = parse_scene(top.object("scene"));
  spec.protocol = parse_protocol(top.object("protocol"), spec.scene, base_dir);
  if (top.has("output")) {
    JsonFields o = top.object("output");
    spec.output.dump_every = o.integer("dump_every", 0, 0, std::numeric_limits<long long>::max());
    o.finish();
  }
  const nlohmann::json& m = top.raw("measure");
  if (!m.is_null()) {
    if (!m.is_object()) top.problem("measure", "must be a JSON object, got " + describe(m));
    spec.measure = m;
  }
  top.finish();
  top.throw_if_failed();
  if (spec.scene.polydispersity == "list" &&
      static_cast<long long>(spec.scene.radii.size()) != spec.scene.n)
    throw InputError("scene.polydispersity.radii",
                     "lists " + std::to_string(spec.scene.radii.size()) +
                         " radii but scene.n = " + std::to_string(spec.scene.n));
  // Refuse up front what would exhaust memory: about 1 KB a particle with lists and history.
  const double bytes = 1024.0 * static_cast<double>(spec.scene.n);
  if (bytes > 16e9)
    throw InputError("scene.n", std::to_string(spec.scene.n) + " particles would need about " +
                                    std::to_string(static_cast<long long>(bytes / 1e9)) +
                                    " GB of memory");
  return spec;
}

JobSpec read_job_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError("job", "cannot open \"" + path + "\"");
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {  // syntax, and numbers beyond double range
    throw InputError("job", describe(nlohmann::json(path)) + " is not valid JSON: " + e.what());
  }
  return parse_job(j, std::filesystem::path(path).parent_path().string().empty()
                          ? "."
                          : std::filesystem::path(path).parent_path().string());
}

nlohmann::json JobSpec::resolved() const {
  const SceneSpec& s = scene;
  nlohmann::json sc = {{"force_law", force_law_name(s.force_law)},
                       {"n", s.n},
                       {"radius", s.radius},
                       {"density", s.density},
                       {"damping", s.damping},
                       {"rotational_damping", s.rotational_damping},
                       {"seed", s.seed}};
  if (!s.material.empty()) sc["material"] = s.material;
  if (s.force_law == ForceLawKind::kHertzMindlin) {
    sc["shear_modulus"] = s.shear_modulus;
    sc["poisson_ratio"] = s.poisson_ratio;
    sc["friction"] =
        std::isinf(s.friction) ? nlohmann::json("infinity") : nlohmann::json(s.friction);
  } else {
    sc["surface_tension"] = s.surface_tension;
  }
  nlohmann::json poly = {{"kind", s.polydispersity}};
  if (s.polydispersity == "lognormal") poly["width"] = s.polydispersity_width;
  if (s.polydispersity == "list") poly["radii"] = s.radii;
  sc["polydispersity"] = poly;
  const ProtocolSpec& p = protocol;
  nlohmann::json pr = {{"kind", p.kind},
                       {"phi_start", p.phi_start},
                       {"dt_fraction", p.dt_fraction},
                       {"skin", p.skin},
                       {"log_every", p.log_every},
                       {"max_overlap_ratio", p.max_overlap_ratio},
                       {"checkpoint_end", p.checkpoint_end}};
  if (p.dt > 0) pr["dt"] = p.dt;
  nlohmann::json st = {{"kind", contract::name(p.start.kind)}};
  if (!p.start.path.empty()) st["path"] = p.start.path;
  pr["start"] = st;
  if (p.kind == "compress_relax") {
    pr["phi"] = p.phi;
    pr["rate"] = p.rate;
    pr["rate_unit"] = rate_unit_name(p.rate_unit);
    pr["checkpoint_phi"] = p.checkpoint_phi;
    pr["relax"] = {{"window", p.relax.window},
                   {"tolerance", p.relax.tolerance},
                   {"max_steps", p.relax.max_steps},
                   {"pressure_floor", p.relax.pressure_floor},
                   {"kinetic_floor", p.relax.kinetic_floor},
                   {"method", contract::name(p.relax.method)},
                   {"force_tolerance", p.relax.force_tolerance},
                   {"stop_on_creep", p.relax.stop_on_creep},
                   {"stop_when_certain", p.relax.stop_when_certain},
                   {"certain_tolerance", p.relax.certain_tolerance},
                   {"certain_horizon", p.relax.certain_horizon}};
    // Only when set, so that the jobs of every study written before it keep their spec.
    if (p.relax.dt_fraction > 0) pr["relax"]["dt_fraction"] = p.relax.dt_fraction;
    if (p.relax.dt_after > 0) pr["relax"]["dt_after"] = p.relax.dt_after;
  } else {
    pr["steps"] = p.steps;
  }
  return {{"scene", sc},
          {"protocol", pr},
          {"output", {{"dump_every", output.dump_every}}},
          {"measure", measure}};
}

}  // namespace jamlab
