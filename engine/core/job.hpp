#pragma once
// A job: one compress-and-relax (or fixed-step) run of one scene. Parsed strictly from JSON;
// every field, its unit and its default are listed in docs/job-reference.md.
#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "contract/relax_method.hpp"
#include "contract/start_kind.hpp"
#include "core/compression_rate.hpp"

namespace jamlab {

enum class ForceLawKind { kHertzMindlin, kEmulsionNonlinear, kEmulsionLinear };

struct SceneSpec {
  std::string material;  // "" or a preset: glass_beads, silicone_droplets
  ForceLawKind force_law = ForceLawKind::kHertzMindlin;
  long long n = 0;
  double radius = 0;                    // mean radius [m]
  std::string polydispersity = "none";  // none | lognormal | list
  double polydispersity_width = 0;      // std. dev. of ln R (lognormal)
  std::vector<double> radii;            // list [m]
  double density = 0;                   // [kg/m^3]
  double shear_modulus = 0;             // G [Pa]   (hertz_mindlin)
  double poisson_ratio = 0;             // nu       (hertz_mindlin)
  double friction = 0;                  // mu, +inf for "infinity" (hertz_mindlin)
  double surface_tension = 0;           // sigma [N/m] (emulsions)
  double damping = 0;                   // b of F = -b m v [1/s]
  double rotational_damping = 0;        // b_rot of T = -b_rot I omega [1/s]
  std::uint64_t seed = 1;

  bool frictional() const { return force_law == ForceLawKind::kHertzMindlin && friction > 0; }
};

struct RelaxSpec {
  contract::RelaxMethod method = contract::RelaxMethod::damped_md;
  double force_tolerance = 1e-6;  // fire: residual force / mean contact force at the end
  long long window = 20000;       // steps over which the pressure must stay put
  double tolerance = 1e-3;        // allowed relative spread of the pressure over the window
  long long max_steps = 1000000;  // then status not_converged
  double pressure_floor = 0;      // [Pa] below it the pressure counts as zero
  double kinetic_floor = 0;       // [J per particle] below it the packing is at rest
  bool stop_on_creep = false;     // stop a hypostatic packing losing pressure (monitor)
  // Stop as soon as the classification is certain (monitor): bisection probes need only it.
  bool stop_when_certain = false;
  double certain_tolerance = 1e-2;  // pressure spread over a window a rigid network may keep
  // With stop_when_certain and damped MD: windows within which a falling pressure, whatever
  // the network, must be projected to reach the floor to stop as unjammed; 0 turns it off.
  int certain_horizon = 0;
  // Time step of the relaxation as a fraction of t_ref; 0: the compression's. For relaxations
  // that start from rest (a packing read from a file): one that a fast compression leaves in
  // motion needs the compression's small step, which the answers near phi_c show
  // (docs/job-reference.md, Time step and stability).
  double dt_fraction = 0;
  // Relaxation steps taken at the compression's step before dt_fraction applies (damped MD;
  // 0: from the first step). A fast compression leaves the packing in violent motion for
  // about a window, which needs the small step; what follows is a slow settling that the
  // larger step follows to within 1e-4 in pressure (docs/job-reference.md, Time step and
  // stability). relax.window and the monitor's samples stay spans of time: window steps of
  // the step the relaxation starts with.
  long long dt_after = 0;
};

struct StartSpec {
  contract::StartKind kind = contract::StartKind::random;
  std::string path;
};

struct ProtocolSpec {
  std::string kind = "compress_relax";  // compress_relax | run
  double phi_start = 0.2;
  double phi = 0;                             // target volume fraction (compress_relax)
  double rate = 0;                            // compression rate, in rate_unit
  RateUnit rate_unit = RateUnit::kEdgeSpeed;  // m/s (the default) | 1/s | dimensionless
  long long steps = 0;                        // run: steps to integrate
  double dt_fraction = 0.1;                   // dt = dt_fraction * t_ref
  double dt = 0;                       // explicit time step [s], overrides dt_fraction when > 0
  double skin = 0.1;                   // Verlet skin as a fraction of the mean diameter
  long long log_every = 1000;          // thermo.csv row every this many steps
  double max_overlap_ratio = 0.1;      // xi / R beyond which the run is unstable
  std::vector<double> checkpoint_phi;  // checkpoints during compression at these phi
  bool checkpoint_end = false;
  RelaxSpec relax;
  StartSpec start;
};

struct OutputSpec {
  long long dump_every = 0;  // trajectory.extxyz frame every this many steps; 0: none
};

struct JobSpec {
  SceneSpec scene;
  ProtocolSpec protocol;
  OutputSpec output;
  nlohmann::json measure = nlohmann::json::object();  // validated by the measurement module
  nlohmann::json source;                              // the job as given

  // The job as run: every default filled in (echoed into result.json).
  nlohmann::json resolved() const;
};

// Throws InputError naming the field and value. `base_dir` resolves relative start paths.
JobSpec parse_job(const nlohmann::json& job, const std::string& base_dir = ".");
JobSpec read_job_file(const std::string& path);

const char* force_law_name(ForceLawKind k);

}  // namespace jamlab
