#include "core/run_job.hpp"

#include <spdlog/spdlog.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>

#include "contract/worker_errors.hpp"
#include "core/checkpoint.hpp"
#include "core/fire_minimizer.hpp"
#include "core/force_laws.hpp"
#include "core/heartbeat.hpp"
#include "core/initial_config.hpp"
#include "core/relaxation_monitor.hpp"
#include "core/scene_physics.hpp"
#include "core/snapshot.hpp"
#include "core/stability_guard.hpp"
#include "core/stiffest_mode.hpp"
#include "core/thermo_log.hpp"
#include "core/touching_pairs.hpp"
#include "core/trajectory_dump.hpp"

namespace jamlab {

using contract::Classification;
using contract::RelaxMethod;
using contract::ResultStatus;
using contract::StartKind;

namespace {

System initial_system(const JobSpec& job, double dt) {
  const StartSpec& st = job.protocol.start;
  System sys;
  if (st.kind == StartKind::random) {
    random_start(job.scene, job.protocol.phi_start, sys);
  } else if (st.kind == StartKind::extxyz) {
    extxyz_start(job.scene, st.path, sys);
  } else {
    CheckpointMeta meta;
    try {
      sys = read_checkpoint(st.path, &meta);
    } catch (const std::runtime_error& e) {
      throw InputError("protocol.start.path", e.what());
    }
    if (static_cast<long long>(sys.particles.size()) != job.scene.n)
      throw InputError("scene.n", std::to_string(job.scene.n) + " but the checkpoint holds " +
                                      std::to_string(sys.particles.size()) + " particles");
    if (sys.particles.rotational() != job.scene.frictional())
      throw InputError("protocol.start.path",
                       "checkpoint and scene disagree on friction (rotations)");
    if (meta.dt != dt)
      spdlog::warn(
          "checkpoint was integrated with dt = {:.6g} s, this job uses {:.6g} s: the "
          "continuation will not match an uninterrupted run",
          meta.dt, dt);
  }
  return sys;
}

// A start read from a file must be a state the model can integrate: no overlap beyond
// protocol.max_overlap_ratio (the force law's validity), checked before any force is computed
// so that it is the user's file, not the run, that is reported.
void check_start_overlaps(const JobSpec& job, const System& sys) {
  if (job.protocol.start.kind == StartKind::random) return;
  // On a copy of positions and box: the run's own neighbour list (and the springs a
  // checkpoint hands to its first build) must not be touched before the run starts.
  System probe;
  probe.particles = sys.particles;
  probe.box = sys.box;
  const Particles& p = probe.particles;
  double mean_radius = 0;
  for (double r : p.radius) mean_radius += r;
  mean_radius /= static_cast<double>(std::max<std::size_t>(1, p.size()));
  probe.list.set_skin(job.protocol.skin * 2 * mean_radius);
  probe.list.build(p, probe.box);
  double worst = 0;
  std::size_t wi = 0, wj = 0;
  for_each_touching_pair(probe, [&](const TouchingPair& t) {
    const double ratio = t.overlap / std::min(p.radius[t.i], p.radius[t.j]);
    if (ratio > worst) worst = ratio, wi = t.i, wj = t.j;
  });
  if (worst <= job.protocol.max_overlap_ratio) return;
  // extxyz: particle i is on line i + 3 (count, comment, then one line per particle).
  const std::string where =
      job.protocol.start.kind == StartKind::extxyz
          ? " (lines " + std::to_string(wi + 3) + " and " + std::to_string(wj + 3) + ")"
          : "";
  throw InputError("protocol.start.path",
                   "\"" + job.protocol.start.path + "\": particles " + std::to_string(wi) +
                       " and " + std::to_string(wj) + where + " overlap by xi/R = " +
                       std::to_string(worst) + ", beyond protocol.max_overlap_ratio = " +
                       std::to_string(job.protocol.max_overlap_ratio));
}

}  // namespace

void check_start(const JobSpec& job) {
  if (job.protocol.start.kind == StartKind::random) return;
  System sys = initial_system(job, time_step(job.scene, job.protocol));
  check_start_overlaps(job, sys);
}

namespace {

// The stiffest-mode bound costs about one force evaluation; overlaps change slowly enough
// that every 100 steps catches a bad time step long before results are written.
constexpr long long kTimeStepCheckEvery = 100;

std::string checkpoint_name(double phi) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "checkpoint-phi-%.6f.bin", phi);
  return buf;
}

double pressure_of(const ForceTally& t, double volume) {
  return t.virial_trace / (3 * volume);
}

// "M' contacts between N' non-rattlers, a rigid packing needs at least K": the count that
// both hypostatic verdicts (creep while relaxing, and the final one) give in their message.
std::string rigidity_text(const measure::RigidityCount& c) {
  return std::to_string(c.contacts) + " contacts between " + std::to_string(c.particles) +
         " non-rattlers, a rigid packing needs at least " + std::to_string(c.needed);
}

// Why a probe stopped by relax.stop_when_certain stopped, whichever method relaxed it.
std::string certain_message(bool jammed, const measure::RigidityCount& count,
                            const RelaxationMonitor& monitor, const RelaxSpec& spec) {
  if (jammed)
    return "certain (relax.stop_when_certain): rigid over the whole window, now " +
           rigidity_text(count) + ", pressure spread " + std::to_string(monitor.spread()) +
           " within " + std::to_string(spec.certain_tolerance);
  return "certain (relax.stop_when_certain): hypostatic over the whole window, now " +
         rigidity_text(count) + ", pressure falling exponentially from " +
         std::to_string(monitor.window_first()) + " to " + std::to_string(monitor.window_last()) +
         " Pa towards the floor";
}

// The paper's relaxation: damped MD at constant volume until RelaxationMonitor decides. The
// monitor sees the translational kinetic energy only: the paper damps translation alone, so
// grains that spun up during compression keep spinning in an unjammed packing, and with
// rotation counted such packings ran to relax.max_steps, most of a small study's steps. A
// spinning grain whose centre is at rest cannot touch anything, so the answer is certain.
// `rigidity` counts the current packing's contacts (relax.stop_on_creep only); `switch_dt`
// changes to relax.dt_fraction's step after relax.dt_after steps and returns the new step
// over the old.
template <class Advance, class Yielded, class Rigidity, class SwitchDt>
void relax_with_damped_md(System& sys, const Particles& p, const RelaxSpec& spec, StepReport& rep,
                          Advance& advance, Yielded& yielded, Rigidity& rigidity,
                          SwitchDt& switch_dt, RunOutcome& out) {
  // The monitor counts observations, and the first is the compressed state before any
  // relaxation step: max_steps relaxation steps are max_steps + 1 observations.
  RelaxSpec counted = spec;
  counted.max_steps = spec.max_steps + 1;
  RelaxationMonitor monitor(counted, static_cast<long long>(p.size()));
  measure::RigidityCount last_count;
  const std::function<bool()> hypostatic = [&]() {
    last_count = rigidity();
    return !last_count.rigid();
  };
  auto verdict = RelaxationMonitor::Verdict::kContinue;
  auto observe = [&]() {
    return monitor.observe(pressure_of(rep.tally, sys.box.volume()), rep.kinetic, hypostatic);
  };
  if (!yielded()) verdict = observe();
  while (verdict == RelaxationMonitor::Verdict::kContinue && !yielded()) {
    if (spec.dt_after > 0 && monitor.steps() - 1 == spec.dt_after)
      monitor.set_step_weight(switch_dt());
    advance(0);
    verdict = observe();
  }
  out.relax_steps = std::max(0LL, monitor.steps() - 1);
  out.pressure_spread = monitor.spread();
  const double pr = pressure_of(rep.tally, sys.box.volume());
  using V = RelaxationMonitor::Verdict;
  if (verdict == V::kJammed) {
    out.classification = Classification::jammed;
  } else if (verdict == V::kUnjammed) {
    out.classification = Classification::unjammed;
  } else if (verdict == V::kCertainJammed || verdict == V::kCertainUnjammed) {
    const bool jammed = verdict == V::kCertainJammed;
    out.classification = jammed ? Classification::jammed : Classification::unjammed;
    out.message = certain_message(jammed, last_count, monitor, spec);
  } else if (verdict == V::kCertainFall) {
    out.classification = Classification::unjammed;
    out.message =
        "certain (relax.stop_when_certain, relax.certain_horizon = " +
        std::to_string(spec.certain_horizon) + "): pressure falling from " +
        std::to_string(monitor.window_first()) + " to " + std::to_string(monitor.window_last()) +
        " Pa over the window, projected to reach the floor " + std::to_string(spec.pressure_floor) +
        " Pa within " + std::to_string(spec.certain_horizon) + " windows; now " +
        rigidity_text(last_count);
  } else if (verdict == V::kCreep) {
    out.classification = Classification::unjammed;
    out.message = "creep (relax.stop_on_creep): hypostatic over the whole window, now " +
                  rigidity_text(last_count) + ", while the pressure fell from " +
                  std::to_string(monitor.window_first()) + " to " +
                  std::to_string(monitor.window_last()) + " Pa";
  } else {
    out.status = ResultStatus::not_converged;
    out.classification =
        pr > spec.pressure_floor ? Classification::jammed : Classification::unjammed;
    out.message =
        "pressure still changing after relax.max_steps = " + std::to_string(spec.max_steps) +
        " steps (" +
        (monitor.window_filled()
             ? "spread " + std::to_string(out.pressure_spread) + " over the window"
             : "the window of relax.window = " + std::to_string(spec.window) +
                   " steps never filled") +
        ")";
  }
}

// FIRE until its own criteria end it, or, with relax.stop_when_certain, until
// RelaxationMonitor finds the answer certain by the rules damped MD's probes stop by, FIRE's
// iterations counting as steps. Only the monitor's certain verdicts are taken: its
// pressure-held-still stop is damped MD's convergence test, and FIRE has its own.
template <class Law, class OnStep, class Rigidity>
void relax_with_fire(System& sys, VelocityVerlet<Law>& vv, const RelaxSpec& spec,
                     double mean_diameter, OnStep& on_step, Rigidity& rigidity, RunOutcome& out) {
  RelaxSpec watched = spec;
  watched.tolerance = -1;  // no spread is within it: the monitor never says kJammed
  watched.stop_on_creep = false;
  watched.max_steps = spec.max_steps + 1;  // FIRE's loop ends the run first
  RelaxationMonitor monitor(watched, static_cast<long long>(sys.particles.size()));
  measure::RigidityCount last_count;
  const std::function<bool()> hypostatic = [&]() {
    last_count = rigidity();
    return !last_count.rigid();
  };
  using V = FireOutcome::Verdict;
  auto certain = [&](const StepReport& rep, double pressure) -> std::optional<V> {
    if (!spec.stop_when_certain) return std::nullopt;
    const auto m = monitor.observe(pressure, rep.kinetic, hypostatic);
    if (m == RelaxationMonitor::Verdict::kCertainJammed) return V::kCertainJammed;
    if (m == RelaxationMonitor::Verdict::kCertainUnjammed) return V::kCertainUnjammed;
    return std::nullopt;
  };
  const FireOutcome f = fire_minimize(sys, vv, spec, mean_diameter, on_step, certain);
  out.relax_steps = f.steps;
  if (f.verdict == V::kExhausted) {
    out.status = ResultStatus::not_converged;
    out.message = "FIRE residual force " + std::to_string(f.residual) +
                  " of the mean contact force after relax.max_steps";
  }
  if (f.verdict == V::kCertainJammed || f.verdict == V::kCertainUnjammed) {
    out.pressure_spread = monitor.spread();
    out.message = certain_message(f.verdict == V::kCertainJammed, last_count, monitor, spec);
  }
  const double pr = f.last.tally.virial_trace / (3 * sys.box.volume());
  out.classification =
      f.verdict == V::kUnjammed || f.verdict == V::kCertainUnjammed || pr < spec.pressure_floor
          ? Classification::unjammed
          : Classification::jammed;
}

// A packing whose pressure held still but whose contact network is hypostatic is not jammed:
// it is creeping towards zero pressure more slowly than the relaxation window can see (near
// phi_c the slowest modes of damped MD, and FIRE's force criterion, are both fooled by this).
void classify_by_rigidity(RunOutcome& out) {
  out.rigidity = measure::count_rigidity(out.packing);
  if (out.classification != Classification::jammed || out.rigidity.rigid()) return;
  out.classification = Classification::unjammed;
  if (!out.message.empty()) out.message += "; ";
  out.message += "hypostatic: " + rigidity_text(out.rigidity) + ", so the remaining pressure " +
                 std::to_string(out.pressure) + " Pa is creep, not jamming";
}

double mean_radius_of(const Particles& p) {
  double mean_radius = 0;
  for (double r : p.radius) mean_radius += r;
  return mean_radius / static_cast<double>(p.size());
}

System checked_start(const JobSpec& job, double dt) {
  System sys = initial_system(job, dt);
  check_start_overlaps(job, sys);
  sys.list.set_skin(job.protocol.skin * 2 * mean_radius_of(sys.particles));
  return sys;
}

// Everything one run holds while its stages advance it: the system, the integrator and the
// guard, the files it writes, and the outcome being filled in. Members are built in the order
// declared, so the start state is checked before any output file is opened.
template <class Law>
struct RunState {
  RunState(const JobSpec& j, const Law& l, const std::string& dir, const RunHooks& h)
      : job(j),
        law(l),
        out_dir(dir),
        hooks(h),
        wall_start(std::chrono::steady_clock::now()),
        dt(time_step(j.scene, j.protocol)),
        t_ref(reference_time(j.scene)),
        sys(checked_start(j, dt)),
        mean_radius(mean_radius_of(sys.particles)),
        rate(j.protocol.rate_unit, j.protocol.rate, t_ref, j.scene.radius),
        target_edge(j.protocol.kind == "compress_relax"
                        ? std::cbrt(sys.particles.solid_volume() / j.protocol.phi)
                        : 0),
        vv(l, dt, j.scene.damping, j.scene.rotational_damping, h.threads),
        guard(j.protocol.max_overlap_ratio, sys.particles.min_radius(), dt, Law::kName),
        first_step(sys.step),
        rep(first_forces()),
        thermo(dir + "/thermo.csv", j.protocol.log_every),
        dump(dir + "/trajectory.extxyz", j.output.dump_every),
        heartbeat(dir, sys.step),
        meta{dt, j.resolved().dump()},
        friction(j.scene.frictional() ? j.scene.friction : 0.0) {
    out.dt = out.relax_dt = dt;
    out.t_ref = t_ref;
    out.rate = rate.at_edge(target_edge);
    dump.write(sys);
  }

  // One step to the box edge new_edge (0: keep it), with every check and output it owes.
  void advance(double new_edge) {
    rep = vv.step(sys, new_edge);
    guard.check(rep, sys.step);
    heartbeat.beat(sys.step, [&] { return sys.phi(); });
    if (sys.step % kTimeStepCheckEvery == 0)
      guard.check_time_step(stiffest_mode_omega(sys, law), sys.step);
    log_step();
  }
  // After a step someone else took (FIRE's own loop).
  void observed(const StepReport& r) {
    rep = r;
    guard.check(rep, sys.step);
    heartbeat.beat(sys.step, [&] { return sys.phi(); });
    log_step();
  }
  void save(const std::string& name, double phi) {
    write_checkpoint(out_dir + "/" + name, sys, meta);
    out.checkpoints.push_back({phi, sys.step, name});
  }
  bool yielded() const { return hooks.yield && hooks.yield->load(); }
  // From here on the relaxation's time step. Velocity Verlet's steps are self-contained (both
  // half kicks inside one step), so the step may change between two of them; the springs
  // integrate each step over its own dt.
  void use_relax_dt() {
    const double fraction = job.protocol.relax.dt_fraction;
    out.relax_dt = fraction > 0 ? fraction * t_ref : dt;
    if (out.relax_dt == vv.dt()) return;
    vv.set_dt(out.relax_dt);
    guard.set_dt(out.relax_dt);
    spdlog::info(
        "relaxation at dt = {:.4g} s = {:.4g} t_ref (relax.dt_fraction); omega dt = {:.3g} "
        "at xi = 0.01 R",
        out.relax_dt, fraction, omega_dt(job.scene, out.relax_dt, 0.01));
  }

  const JobSpec& job;
  const Law& law;
  const std::string& out_dir;
  const RunHooks& hooks;
  const std::chrono::steady_clock::time_point wall_start;
  const double dt, t_ref;
  RunOutcome out;
  System sys;
  const double mean_radius;
  const CompressionRate rate;
  const double target_edge;
  VelocityVerlet<Law> vv;
  StabilityGuard guard;
  const long long first_step;
  StepReport rep;
  ThermoLog thermo;
  TrajectoryDump dump;
  Heartbeat heartbeat;
  const CheckpointMeta meta;
  const double friction;

 private:
  StepReport first_forces() {
    if (sys.forces_valid) {
      vv.prepare(sys);  // forces come from the checkpoint: recomputing would advance springs
      return observe_state(sys, law);
    }
    StepReport r;
    r.tally = vv.evaluate(sys);
    try {
      guard.check(r, sys.step);
    } catch (const UnstableError& e) {
      // Before the first step only the start can be at fault: a random start never overlaps.
      throw InputError("protocol.start.path", "the start state \"" + job.protocol.start.path +
                                                  "\" is outside the model: " + e.what());
    }
    return r;
  }
  void log_step() {
    if (thermo.due(sys.step)) thermo.write(sys, rep, pressure_of(rep.tally, sys.box.volume()));
    if (dump.due(sys.step)) dump.write(sys);
  }
};

template <class Law>
void log_start(const RunState<Law>& r) {
  const SceneSpec& scene = r.job.scene;
  const ProtocolSpec& proto = r.job.protocol;
  spdlog::info(
      "{}: N = {}, phi = {:.6f}, dt = {:.4g} s = {:.4g} t_ref (t_ref = {:.4g} s); "
      "omega dt = {:.3g} at xi = 0.01 R (Verlet limit 2, margin {:.1f}x); rate {:.4g} {} = "
      "{:.4g} m/s = {:.4g} 1/s = {:.3g} (2R / t_ref) at the target edge",
      Law::kName, r.sys.particles.size(), r.sys.phi(), r.dt, r.dt / r.t_ref, r.t_ref,
      omega_dt(scene, r.dt, 0.01), 2 / omega_dt(scene, r.dt, 0.01), proto.rate,
      rate_unit_name(proto.rate_unit), r.out.rate.edge_speed, r.out.rate.strain_rate,
      r.out.rate.dimensionless);
}

// Isotropic compression at the protocol's rate down to the target edge, writing the
// checkpoints asked for on the way (branch points for bisections).
template <class Law>
class CompressionStage {
 public:
  explicit CompressionStage(RunState<Law>& r) : r_(r) {}
  void run() {
    const ProtocolSpec& proto = r_.job.protocol;
    System& sys = r_.sys;
    if (sys.box.edge < r_.target_edge)
      throw InputError("protocol.phi", "target " + std::to_string(proto.phi) +
                                           " lies below the starting phi " +
                                           std::to_string(sys.phi()));
    std::vector<double> marks = proto.checkpoint_phi;
    std::sort(marks.begin(), marks.end());
    std::size_t next_mark = 0;
    while (next_mark < marks.size() && marks[next_mark] <= sys.phi()) ++next_mark;
    while (sys.box.edge > r_.target_edge) {
      if (r_.yielded()) break;
      const long long k = sys.step + 1;
      double e = r_.rate.edge_at(sys.anchor_edge, sys.anchor_step, k, r_.dt);
      // Within rounding of the target is the target: otherwise a schedule that lands on it
      // exactly can leave the box a few ulps large and take one more, clamped, step.
      if (e <= r_.target_edge * (1 + 1e-12)) e = r_.target_edge;
      r_.advance(e);
      ++r_.out.compression_steps;
      while (next_mark < marks.size() && sys.phi() >= marks[next_mark]) {
        if (marks[next_mark] < proto.phi) r_.save(checkpoint_name(marks[next_mark]), sys.phi());
        ++next_mark;
      }
    }
  }

 private:
  RunState<Law>& r_;
};

// Relaxation at constant volume until the classification is known: damped MD (the paper's),
// or FIRE where the scene has an energy to minimise.
template <class Law>
class RelaxationStage {
 public:
  explicit RelaxationStage(RunState<Law>& r) : r_(r) {}
  void run() {
    const RelaxSpec& spec = r_.job.protocol.relax;
    if (spec.dt_after == 0) r_.use_relax_dt();
    auto rigidity = [&]() {
      return measure::count_rigidity(snapshot(r_.sys, r_.law, r_.friction));
    };
    if constexpr (!Law::kTangential) {
      if (spec.method == RelaxMethod::fire) {
        auto hook = [&](const StepReport& rep) { r_.observed(rep); };
        relax_with_fire(r_.sys, r_.vv, spec, 2 * r_.mean_radius, hook, rigidity, r_.out);
        return;
      }
    }
    auto advance = [&](double e) { r_.advance(e); };
    auto yielded = [&]() { return r_.yielded(); };
    auto switch_dt = [&]() {
      const double before = r_.vv.dt();
      r_.use_relax_dt();
      return r_.vv.dt() / before;
    };
    relax_with_damped_md(r_.sys, r_.sys.particles, spec, r_.rep, advance, yielded, rigidity,
                         switch_dt, r_.out);
  }

 private:
  RunState<Law>& r_;
};

template <class Law>
void record_unstable(RunState<Law>& r, const UnstableError& e) {
  r.thermo.flush();
  r.out.status = ResultStatus::unstable;
  r.out.message = e.what();
  r.out.unstable_step = e.step();
  r.out.unstable_cause = e.cause();
  r.out.classification.reset();
}

// The final packing and everything measured from it (not for an unstable run).
template <class Law>
void record_packing(RunState<Law>& r) {
  RunOutcome& out = r.out;
  System& sys = r.sys;
  const Particles& p = sys.particles;
  r.heartbeat.mark(sys.step, sys.phi(), "measure");
  if (r.thermo.last_written() != sys.step)
    r.thermo.write(sys, r.rep, out.pressure);  // the final state always has a row
  if (r.job.protocol.checkpoint_end && out.status != ResultStatus::yielded)
    r.save("checkpoint-end.bin", out.phi);
  out.packing = snapshot(sys, r.law, r.friction);
  classify_by_rigidity(out);
  out.extras.step = sys.step;
  out.extras.time = sys.time;
  out.extras.omega.assign(p.size(), measure::Vec{0, 0, 0});
  out.extras.force.resize(p.size());
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.rotational()) out.extras.omega[i] = {p.omega[i].x, p.omega[i].y, p.omega[i].z};
    out.extras.force[i] = {p.force[i].x, p.force[i].y, p.force[i].z};
  }
  out.omega_dt_end = stiffest_mode_omega(sys, r.law) * r.vv.dt();
  out.potential_energy = contact_energy(sys, r.law);
}

template <class Law>
void finish(RunState<Law>& r) {
  RunOutcome& out = r.out;
  if (out.status != ResultStatus::unstable && r.yielded()) {
    out.status = ResultStatus::yielded;
    out.message = "SIGUSR1: checkpoint written, continue from checkpoint-yield.bin";
    r.save("checkpoint-yield.bin", r.sys.phi());
  }
  out.steps = r.sys.step - r.first_step;
  out.time = r.sys.time;
  out.phi = r.sys.phi();
  out.edge = r.sys.box.edge;
  out.last = r.rep;
  out.list_builds = r.sys.list.builds();
  out.pressure = pressure_of(r.rep.tally, r.sys.box.volume());
  if (out.status != ResultStatus::unstable) record_packing(r);
  r.thermo.flush();
  r.dump.finish(r.sys);
  out.wall_time =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - r.wall_start).count();
}

template <class Law>
RunOutcome run_with(const JobSpec& job, const Law& law, const std::string& out_dir,
                    const RunHooks& hooks) {
  RunState<Law> r(job, law, out_dir, hooks);
  log_start(r);
  try {
    r.guard.check_time_step(stiffest_mode_omega(r.sys, law), r.sys.step);
    if (job.protocol.kind == "compress_relax") {
      CompressionStage<Law>(r).run();
      RelaxationStage<Law>(r).run();
    } else {
      for (long long s = 0; s < job.protocol.steps && !r.yielded(); ++s) r.advance(0);
    }
    r.guard.check_time_step(stiffest_mode_omega(r.sys, law), r.sys.step);  // the state we report
  } catch (const UnstableError& e) {
    record_unstable(r, e);
  }
  finish(r);
  return std::move(r.out);
}

}  // namespace

RunOutcome run_job(const JobSpec& job, const std::string& out_dir, const RunHooks& hooks) {
  std::filesystem::create_directories(out_dir);
  const SceneSpec& s = job.scene;
  switch (s.force_law) {
    case ForceLawKind::kHertzMindlin:
      if (s.friction == 0) {
        HertzFrictionless law;
        law.kn = make_hertz_normal(s).kn;
        return run_with(job, law, out_dir, hooks);
      }
      if (std::isinf(s.friction))
        return run_with(job, make_hertz_mindlin<false>(s), out_dir, hooks);
      return run_with(job, make_hertz_mindlin<true>(s), out_dir, hooks);
    case ForceLawKind::kEmulsionNonlinear:
      return run_with(job, make_emulsion_nonlinear(s), out_dir, hooks);
    case ForceLawKind::kEmulsionLinear:
      return run_with(job, make_emulsion_linear(s), out_dir, hooks);
  }
  throw std::logic_error("unknown force law");
}

}  // namespace jamlab
