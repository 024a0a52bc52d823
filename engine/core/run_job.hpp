#pragma once
// One job from start to finish: initial state, isotropic compression at constant rate,
// relaxation at constant volume (or a fixed number of steps), checkpoints, thermo log.
#include <atomic>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "contract/classification.hpp"
#include "contract/result_status.hpp"
#include "contract/unstable_cause.hpp"
#include "core/compression_rate.hpp"
#include "core/integrator.hpp"
#include "core/job.hpp"
#include "measure/packing.hpp"
#include "measure/packing_io.hpp"
#include "measure/rigidity.hpp"

namespace jamlab {

struct CheckpointInfo {
  double phi = 0;
  long long step = 0;
  std::string path;  // file name inside the output directory
};

struct RunOutcome {
  contract::ResultStatus status =
      contract::ResultStatus::converged;  // never error: that is a throw
  std::string message;
  std::optional<contract::Classification> classification;  // none: run protocol, unstable
  long long steps = 0, compression_steps = 0, relax_steps = 0, unstable_step = -1;
  contract::UnstableCause unstable_cause{};  // UnstableError::cause() when status is unstable
  long long list_builds = 0;
  double wall_time = 0;      // [s]
  double dt = 0, t_ref = 0;  // time step and reference time [s]
  double relax_dt = 0;       // time step of the relaxation [s] (dt unless relax.dt_fraction)
  RateReadings rate;         // the compression rate in all units, at the target box edge
  double time = 0;           // simulated time at the end [s]
  double phi = 0, edge = 0;  // final volume fraction and box edge [m]
  double pressure = 0;       // contact pressure at the end [Pa]
  double pressure_spread = std::numeric_limits<double>::infinity();
  double potential_energy = 0;  // elastic energy of the final contacts [J]
  double omega_dt_end = 0;      // omega dt of the stiffest contact at the final max overlap
  StepReport last;
  std::vector<CheckpointInfo> checkpoints;
  measure::Packing packing;         // final packing (empty when unstable)
  measure::RigidityCount rigidity;  // Maxwell count of the final packing
  measure::ExtxyzExtras extras;     // step, time, angular velocities and forces for final.extxyz
};

struct RunHooks {
  const std::atomic<bool>* yield = nullptr;  // set by SIGUSR1: checkpoint and stop
  // OpenMP threads of the force loop and the integrator. Results are bit-identical for a
  // given thread count; between counts they differ in the last bits (summation order).
  int threads = 1;
};

RunOutcome run_job(const JobSpec& job, const std::string& out_dir, const RunHooks& hooks = {});

// Reads a start file (extxyz or checkpoint) and checks it as run_job would before the first
// step: every value finite, the particle count, no overlap beyond protocol.max_overlap_ratio.
// Throws InputError naming the file, line and field. A random start has nothing to read.
void check_start(const JobSpec& job);

}  // namespace jamlab
