// jamlab-bench: particle-steps per second of relaxation at constant volume for the standard
// scenes (issue 2 and 5), and memory per particle. Packings are compressed once and cached
// in $JAMLAB_BENCH_CACHE (default build/bench-cache).
#include <benchmark/benchmark.h>
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <limits>
#include <stdexcept>
#include <string>

#include "core/integrator.hpp"
#include "core/scene_physics.hpp"
#include "prepared_packing.hpp"

namespace jamlab::bench {
namespace {

std::string cache_dir() {
  const char* c = std::getenv("JAMLAB_BENCH_CACHE");
  return c ? c : "build/bench-cache";
}

double bytes_per_particle(const System& sys) {
  const Particles& p = sys.particles;
  const double n = static_cast<double>(p.size());
  double bytes =
      (p.pos.capacity() + p.vel.capacity() + p.force.capacity() + p.omega.capacity() +
       p.torque.capacity()) *
          sizeof(Vec3) +
      (p.radius.capacity() + p.mass.capacity() + p.inv_mass.capacity() + p.inv_inertia.capacity()) *
          sizeof(double);
  bytes += (sys.list.neighbour.capacity() + sys.list.row_start.capacity()) * sizeof(std::uint32_t);
  bytes += sys.history.spring.capacity() * sizeof(Vec3);
  bytes += n * sizeof(Vec3);  // the list's reference positions
  return bytes / n;
}

// Resident set size of this process [bytes], from /proc/self/statm.
double resident_bytes() {
  std::FILE* f = std::fopen("/proc/self/statm", "r");
  long pages = 0, resident = 0;
  if (f) {
    if (std::fscanf(f, "%ld %ld", &pages, &resident) != 2) resident = 0;
    std::fclose(f);
  }
  return static_cast<double>(resident) * static_cast<double>(sysconf(_SC_PAGESIZE));
}

template <class Law>
void relax(benchmark::State& state, const Scene& scene, Law (*make)(const SceneSpec&),
           int threads) {
  JobSpec spec;
  System sys = prepared(scene, cache_dir(), &spec);
  const Law law = make(spec.scene);
  VelocityVerlet<Law> vv(law, time_step(spec.scene, spec.protocol), spec.scene.damping, 0, threads);
  double mean_r = 0;
  for (double r : sys.particles.radius) mean_r += r;
  sys.list.set_skin(spec.protocol.skin * 2 * mean_r / sys.particles.size());
  vv.prepare(sys);
  const long builds_before = sys.list.builds();
  long long steps = 0;
  for (auto _ : state) {
    for (int k = 0; k < 100; ++k) vv.step(sys);
    steps += 100;
  }
  const double n = static_cast<double>(sys.particles.size());
  state.counters["particle_steps_per_s"] =
      benchmark::Counter(static_cast<double>(steps) * n, benchmark::Counter::kIsRate);
  state.counters["bytes_per_particle"] = bytes_per_particle(sys);
  // What the process holds, all of it (binary, allocator, buffers): the honest upper bound.
  state.counters["rss_bytes_per_particle"] = resident_bytes() / n;
  state.counters["list_builds"] = static_cast<double>(sys.list.builds() - builds_before);
  state.counters["pairs_per_particle"] = static_cast<double>(sys.list.pairs()) / n;
  state.counters["phi"] = sys.phi();
  state.counters["threads"] = threads;
}

// One neighbour-list build of the scene's packing (cell list, then each row sorted): relaxed
// packings rebuild every few hundred to thousand steps, FIRE's more often than damped MD's.
void list_build(benchmark::State& state, const Scene& scene) {
  JobSpec spec;
  System sys = prepared(scene, cache_dir(), &spec);
  double mean_r = 0;
  for (double r : sys.particles.radius) mean_r += r;
  sys.list.set_skin(spec.protocol.skin * 2 * mean_r / sys.particles.size());
  for (auto _ : state) {
    sys.list.build(sys.particles, sys.box);
    benchmark::DoNotOptimize(sys.list.neighbour.data());
  }
  const double n = static_cast<double>(sys.particles.size());
  state.counters["particles_per_s"] =
      benchmark::Counter(static_cast<double>(state.iterations()) * n, benchmark::Counter::kIsRate);
  state.counters["pairs_per_particle"] = static_cast<double>(sys.list.pairs()) / n;
}

HertzFrictionless frictionless(const SceneSpec& s) {
  HertzFrictionless h;
  h.kn = make_hertz_normal(s).kn;
  return h;
}

template <class Law>
void add(const Scene& scene, Law (*make)(const SceneSpec&), int threads) {
  const std::string name = "relax/" + scene.name + "/threads:" + std::to_string(threads);
  benchmark::RegisterBenchmark(
      name.c_str(), [scene, make, threads](benchmark::State& s) { relax(s, scene, make, threads); })
      ->Unit(benchmark::kMillisecond)
      ->UseRealTime();
}

void register_all() {
  const double inf = std::numeric_limits<double>::infinity();
  for (int threads : {1, 2}) {
    add(glass_beads(10000, 0.3, 0.64), &make_hertz_mindlin<true>, threads);
    add(glass_beads(10000, 0, 0.64), &frictionless, threads);
    add(glass_beads(10000, inf, 0.60), &make_hertz_mindlin<false>, threads);
    add(silicone_droplets(10000, 0.66), &make_emulsion_nonlinear, threads);
  }
  // Scale: cost per particle-step from 1e3 to 1e6 grains.
  for (long long n : {1000LL, 100000LL, 1000000LL})  // 1e4 is the first scene above
    add(glass_beads(n, 0.3, 0.64), &make_hertz_mindlin<true>, 1);
  // Threads where a step is long enough to hide the fork, join and barriers.
  add(glass_beads(100000, 0.3, 0.64), &make_hertz_mindlin<true>, 2);
  for (const Scene& scene : {glass_beads(10000, 0.3, 0.64), silicone_droplets(10000, 0.66)})
    benchmark::RegisterBenchmark(("list_build/" + scene.name).c_str(),
                                 [scene](benchmark::State& s) { list_build(s, scene); })
        ->Unit(benchmark::kMillisecond)
        ->UseRealTime();
}

// The scene's packing as a LAMMPS data file (atom_style sphere, with velocities), and an
// include file with the constants its deck needs, so that tools/bench/lammps-compare relaxes
// exactly the packing jamlab-bench relaxes.
void export_lammps(const Scene& scene, const std::string& out_dir) {
  JobSpec spec;
  System sys = prepared(scene, cache_dir(), &spec);
  const Particles& p = sys.particles;
  const double L = sys.box.edge;
  std::filesystem::create_directories(out_dir);
  const std::string base = out_dir + "/" + scene.name;
  std::FILE* f = std::fopen((base + ".data").c_str(), "w");
  if (!f) throw std::runtime_error("cannot write " + base + ".data");
  std::fprintf(f, "jamlab-bench %s, phi %.6f\n\n%zu atoms\n1 atom types\n\n", scene.name.c_str(),
               sys.phi(), p.size());
  std::fprintf(f, "0 %.17g xlo xhi\n0 %.17g ylo yhi\n0 %.17g zlo zhi\n\nAtoms # sphere\n\n", L, L,
               L);
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double r = p.radius[i];
    const double rho = p.mass[i] / (4.0 / 3.0 * M_PI * r * r * r);
    std::fprintf(f, "%zu 1 %.17g %.17g %.17g %.17g %.17g\n", i + 1, 2 * r, rho,
                 PeriodicBox::wrap1(p.pos[i].x, L), PeriodicBox::wrap1(p.pos[i].y, L),
                 PeriodicBox::wrap1(p.pos[i].z, L));
  }
  std::fprintf(f, "\nVelocities\n\n");
  for (std::size_t i = 0; i < p.size(); ++i) {
    const Vec3 w = p.omega.empty() ? Vec3{} : p.omega[i];
    std::fprintf(f, "%zu %.17g %.17g %.17g %.17g %.17g %.17g\n", i + 1, p.vel[i].x, p.vel[i].y,
                 p.vel[i].z, w.x, w.y, w.z);
  }
  std::fclose(f);
  double r_min = p.radius[0], r_max = p.radius[0];
  for (double r : p.radius) r_min = std::min(r_min, r), r_max = std::max(r_max, r);
  if (r_max > r_min * (1 + 1e-12))
    spdlog::warn("{}: polydisperse; LAMMPS's fix viscous uses one gamma for all", scene.name);
  std::FILE* v = std::fopen((base + ".in").c_str(), "w");
  if (!v) throw std::runtime_error("cannot write " + base + ".in");
  // fix viscous applies F = -gamma v; jamlab's global damping is F = -b m v.
  std::fprintf(v,
               "variable dt equal %.17g\nvariable gamma equal %.17g\nvariable G equal %.17g\n"
               "variable nu equal %.17g\nvariable mu equal %.17g\nvariable skin equal %.17g\n",
               time_step(spec.scene, spec.protocol), spec.scene.damping * p.mass[0],
               spec.scene.shear_modulus, spec.scene.poisson_ratio,
               std::isinf(spec.scene.friction) ? 1e30 : spec.scene.friction,
               spec.protocol.skin * 2 * r_max);
  std::fclose(v);
  std::printf("%s.data\n%s.in\n", base.c_str(), base.c_str());
}

}  // namespace
}  // namespace jamlab::bench

int main(int argc, char** argv) {
  // --export-lammps DIR: write the 10k glass-bead packings for tools/bench/lammps-compare.
  for (int i = 1; i + 1 < argc; ++i)
    if (std::string(argv[i]) == "--export-lammps") {
      spdlog::set_level(spdlog::level::warn);
      jamlab::bench::export_lammps(jamlab::bench::glass_beads(10000, 0.3, 0.64), argv[i + 1]);
      jamlab::bench::export_lammps(jamlab::bench::glass_beads(10000, 0, 0.64), argv[i + 1]);
      return 0;
    }
  // No OMP_WAIT_POLICY here: libgomp reads it when it loads, before main, so only the
  // environment sets it (README, Speed).
  spdlog::set_level(spdlog::level::warn);
  jamlab::bench::register_all();
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
