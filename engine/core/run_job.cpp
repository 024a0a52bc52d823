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

// The paper's relaxation: damped MD at constant volume until RelaxationMonitor decides. The
// monitor sees the translational kinetic energy only: the paper damps translation alone, so
// grains that spun up during compression keep spinning in an unjammed packing, and with
// rotation counted such packings ran to relax.max_steps (68% of the quickstart's steps). A
// spinning grain whose centre is at rest cannot touch anything, so the answer is certain.
// `rigidity` counts the current packing's contacts (relax.stop_on_creep only).
template <class Advance, class Yielded, class Rigidity>
void relax_with_damped_md(System& sys, const Particles& p, const RelaxSpec& spec, StepReport& rep,
                          Advance& advance, Yielded& yielded, Rigidity& rigidity, RunOutcome& out) {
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
  } else if (verdict == V::kCertainJammed) {
    out.classification = Classification::jammed;
    out.message = "certain (relax.stop_when_certain): rigid over the whole window, now " +
                  rigidity_text(last_count) + ", pressure spread " +
                  std::to_string(out.pressure_spread) + " within " +
                  std::to_string(spec.certain_tolerance);
  } else if (verdict == V::kCertainUnjammed) {
    out.classification = Classification::unjammed;
    out.message = "certain (relax.stop_when_certain): hypostatic over the whole window, now " +
                  rigidity_text(last_count) + ", pressure falling exponentially from " +
                  std::to_string(monitor.window_first()) + " to " +
                  std::to_string(monitor.window_last()) + " Pa towards the floor";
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

template <class Law, class OnStep>
void relax_with_fire(System& sys, VelocityVerlet<Law>& vv, const RelaxSpec& spec,
                     double mean_diameter, OnStep& on_step, RunOutcome& out) {
  const FireOutcome f = fire_minimize(sys, vv, spec, mean_diameter, on_step);
  out.relax_steps = f.steps;
  using V = FireOutcome::Verdict;
  if (f.verdict == V::kExhausted) {
    out.status = ResultStatus::not_converged;
    out.message = "FIRE residual force " + std::to_string(f.residual) +
                  " of the mean contact force after relax.max_steps";
  }
  const double pr = f.last.tally.virial_trace / (3 * sys.box.volume());
  out.classification = f.verdict == V::kUnjammed || pr < spec.pressure_floor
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

template <class Law>
RunOutcome run_with(const JobSpec& job, const Law& law, const std::string& out_dir,
                    const RunHooks& hooks) {
  const auto wall_start = std::chrono::steady_clock::now();
  const SceneSpec& scene = job.scene;
  const ProtocolSpec& proto = job.protocol;
  RunOutcome out;
  out.dt = time_step(scene, proto);
  out.t_ref = reference_time(scene);
  System sys = initial_system(job, out.dt);
  check_start_overlaps(job, sys);
  Particles& p = sys.particles;
  double mean_radius = 0;
  for (double r : p.radius) mean_radius += r;
  mean_radius /= static_cast<double>(p.size());
  sys.list.set_skin(proto.skin * 2 * mean_radius);
  const double solid = p.solid_volume();
  const std::string law_name = Law::kName;
  const CompressionRate rate(proto.rate_unit, proto.rate, out.t_ref, scene.radius);
  const double target_edge = proto.kind == "compress_relax" ? std::cbrt(solid / proto.phi) : 0;
  out.rate = rate.at_edge(target_edge);
  spdlog::info(
      "{}: N = {}, phi = {:.6f}, dt = {:.4g} s = {:.4g} t_ref (t_ref = {:.4g} s); "
      "omega dt = {:.3g} at xi = 0.01 R (Verlet limit 2, margin {:.1f}x); rate {:.4g} {} = "
      "{:.4g} m/s = {:.4g} 1/s = {:.3g} (2R / t_ref) at the target edge",
      law_name, p.size(), sys.phi(), out.dt, out.dt / out.t_ref, out.t_ref,
      omega_dt(scene, out.dt, 0.01), 2 / omega_dt(scene, out.dt, 0.01), proto.rate,
      rate_unit_name(proto.rate_unit), out.rate.edge_speed, out.rate.strain_rate,
      out.rate.dimensionless);
  VelocityVerlet<Law> vv(law, out.dt, scene.damping, scene.rotational_damping, hooks.threads);
  StabilityGuard guard(proto.max_overlap_ratio, p.min_radius(), out.dt, law_name);
  const long long first_step = sys.step;
  StepReport rep;
  if (!sys.forces_valid) {
    rep.tally = vv.evaluate(sys);
    try {
      guard.check(rep, sys.step);
    } catch (const UnstableError& e) {
      // Before the first step only the start can be at fault: a random start never overlaps.
      throw InputError("protocol.start.path", "the start state \"" + proto.start.path +
                                                  "\" is outside the model: " + e.what());
    }
  } else {
    vv.prepare(sys);  // forces come from the checkpoint: recomputing would advance springs
    rep = observe_state(sys, law);
  }
  ThermoLog thermo(out_dir + "/thermo.csv", proto.log_every);
  TrajectoryDump dump(out_dir + "/trajectory.extxyz", job.output.dump_every);
  dump.write(sys);
  Heartbeat heartbeat(out_dir, sys.step);
  auto phi_now = [&]() { return sys.phi(); };
  const CheckpointMeta meta{out.dt, job.resolved().dump()};
  auto save = [&](const std::string& name, double phi) {
    write_checkpoint(out_dir + "/" + name, sys, meta);
    out.checkpoints.push_back({phi, sys.step, name});
  };
  auto yielded = [&]() { return hooks.yield && hooks.yield->load(); };
  auto advance_hook = [&](const StepReport& r) {
    rep = r;
    guard.check(rep, sys.step);
    heartbeat.beat(sys.step, phi_now);
    if (thermo.due(sys.step)) thermo.write(sys, rep, pressure_of(rep.tally, sys.box.volume()));
    if (dump.due(sys.step)) dump.write(sys);
  };
  auto advance = [&](double new_edge) {
    rep = vv.step(sys, new_edge);
    guard.check(rep, sys.step);
    heartbeat.beat(sys.step, phi_now);
    if (sys.step % kTimeStepCheckEvery == 0)
      guard.check_time_step(stiffest_mode_omega(sys, law), sys.step);
    if (thermo.due(sys.step)) thermo.write(sys, rep, pressure_of(rep.tally, sys.box.volume()));
    if (dump.due(sys.step)) dump.write(sys);
  };
  const double friction = scene.frictional() ? scene.friction : 0.0;
  auto rigidity = [&]() { return measure::count_rigidity(snapshot(sys, law, friction)); };
  try {
    guard.check_time_step(stiffest_mode_omega(sys, law), sys.step);
    if (proto.kind == "compress_relax") {
      if (sys.box.edge < target_edge)
        throw InputError("protocol.phi", "target " + std::to_string(proto.phi) +
                                             " lies below the starting phi " +
                                             std::to_string(sys.phi()));
      std::vector<double> marks = proto.checkpoint_phi;
      std::sort(marks.begin(), marks.end());
      std::size_t next_mark = 0;
      while (next_mark < marks.size() && marks[next_mark] <= sys.phi()) ++next_mark;
      while (sys.box.edge > target_edge) {
        if (yielded()) break;
        const long long k = sys.step + 1;
        double e = rate.edge_at(sys.anchor_edge, sys.anchor_step, k, out.dt);
        // Within rounding of the target is the target: otherwise a schedule that lands on it
        // exactly can leave the box a few ulps large and take one more, clamped, step.
        if (e <= target_edge * (1 + 1e-12)) e = target_edge;
        advance(e);
        ++out.compression_steps;
        while (next_mark < marks.size() && sys.phi() >= marks[next_mark]) {
          if (marks[next_mark] < proto.phi) save(checkpoint_name(marks[next_mark]), sys.phi());
          ++next_mark;
        }
      }
      if constexpr (!Law::kTangential) {
        if (proto.relax.method == RelaxMethod::fire) {
          relax_with_fire(sys, vv, proto.relax, 2 * mean_radius, advance_hook, out);
        } else {
          relax_with_damped_md(sys, p, proto.relax, rep, advance, yielded, rigidity, out);
        }
      } else {
        relax_with_damped_md(sys, p, proto.relax, rep, advance, yielded, rigidity, out);
      }
    } else {
      for (long long s = 0; s < proto.steps && !yielded(); ++s) advance(0);
    }
    guard.check_time_step(stiffest_mode_omega(sys, law), sys.step);  // the state we report
  } catch (const UnstableError& e) {
    thermo.flush();
    out.status = ResultStatus::unstable;
    out.message = e.what();
    out.unstable_step = e.step();
    out.unstable_cause = e.cause();
    out.classification.reset();
  }
  if (out.status != ResultStatus::unstable && yielded()) {
    out.status = ResultStatus::yielded;
    out.message = "SIGUSR1: checkpoint written, continue from checkpoint-yield.bin";
    save("checkpoint-yield.bin", sys.phi());
  }
  out.steps = sys.step - first_step;
  out.time = sys.time;
  out.phi = sys.phi();
  out.edge = sys.box.edge;
  out.last = rep;
  out.list_builds = sys.list.builds();
  out.pressure = pressure_of(rep.tally, sys.box.volume());
  if (out.status != ResultStatus::unstable) {
    heartbeat.mark(sys.step, sys.phi(), "measure");
    if (thermo.last_written() != sys.step)
      thermo.write(sys, rep, out.pressure);  // the final state always has a row
    if (proto.checkpoint_end && out.status != ResultStatus::yielded)
      save("checkpoint-end.bin", out.phi);
    out.packing = snapshot(sys, law, friction);
    classify_by_rigidity(out);
    out.extras.step = sys.step;
    out.extras.time = sys.time;
    out.extras.omega.assign(p.size(), measure::Vec{0, 0, 0});
    out.extras.force.resize(p.size());
    for (std::size_t i = 0; i < p.size(); ++i) {
      if (p.rotational()) out.extras.omega[i] = {p.omega[i].x, p.omega[i].y, p.omega[i].z};
      out.extras.force[i] = {p.force[i].x, p.force[i].y, p.force[i].z};
    }
    out.omega_dt_end = stiffest_mode_omega(sys, law) * out.dt;
    out.potential_energy = contact_energy(sys, law);
  }
  thermo.flush();
  dump.finish(sys);
  out.wall_time =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  return out;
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
