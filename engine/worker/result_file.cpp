#include "worker/result_file.hpp"

#include <cmath>

#include "jamlab/version.hpp"

namespace jamlab {

namespace {
// JSON has no NaN or infinity; a missing value is null, never a fake number.
nlohmann::json finite_or_null(double x) {
  return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(nullptr);
}

// The compression rate in every unit (docs/rate-unit.md), at the target box edge: a
// constant edge speed has a strain rate that grows as the box shrinks, and the reverse.
// rate_dimensionless, gamma t_ref / (2R), compares rates across materials.
void put_rate(nlohmann::json& r, const JobSpec& job, const RunOutcome& out) {
  r["rate_unit"] = rate_unit_name(job.protocol.rate_unit);
  r["rate_edge_speed"] = out.rate.edge_speed;
  r["rate_strain_rate"] = out.rate.strain_rate;
  r["rate_dimensionless"] = out.rate.dimensionless;
}

// What every result holds, an unstable run's included: the job, how the run went, what it
// cost, and the checkpoints it left.
void put_run_record(nlohmann::json& r, const JobSpec& job, const RunOutcome& out) {
  r["job"] = job.resolved();
  r["status"] = contract::name(out.status);
  r["message"] = out.message;
  r["classification"] = out.classification ? nlohmann::json(contract::name(*out.classification))
                                           : nlohmann::json(nullptr);
  r["engine_version"] = kVersion;
  r["git_commit"] = kGitCommit;
  r["steps"] = out.steps;
  r["compression_steps"] = out.compression_steps;
  r["relax_steps"] = out.relax_steps;
  r["dt"] = out.dt;
  r["relax_dt"] = out.relax_dt;
  r["t_ref"] = out.t_ref;
  put_rate(r, job, out);
  r["time"] = out.time;
  r["wall_time"] = out.wall_time;
  r["particle_steps_per_second"] =
      out.wall_time > 0
          ? static_cast<double>(out.steps) * static_cast<double>(job.scene.n) / out.wall_time
          : 0.0;
  r["neighbour_list_builds"] = out.list_builds;
  r["checkpoints"] = nlohmann::json::array();
  for (const CheckpointInfo& c : out.checkpoints)
    r["checkpoints"].push_back({{"phi", c.phi}, {"step", c.step}, {"path", c.path}});
}

// The state the run ended in, as the engine saw it.
void put_final_state(nlohmann::json& r, const RunOutcome& out) {
  r["phi"] = out.phi;
  r["box"] = out.edge;
  r["pressure_spread"] = finite_or_null(out.pressure_spread);
  r["kinetic_energy"] = out.last.kinetic;
  r["rotational_kinetic_energy"] = out.last.rotational;
  r["max_overlap"] = out.last.tally.max_overlap;
  r["max_overlap_ratio"] = out.last.tally.max_overlap_ratio;
  r["omega_dt"] = out.omega_dt_end;
  r["potential_energy"] = out.potential_energy;
  r["rigidity"] = {{"particles", out.rigidity.particles},
                   {"contacts", out.rigidity.contacts},
                   {"needed", out.rigidity.needed},
                   {"rigid", out.rigidity.rigid()}};
}

// Scalars the orchestrator stores as columns, taken from the measurements so that the two
// can never disagree.
void put_measured_scalars(nlohmann::json& r, const nlohmann::json& m) {
  r["pressure"] = m.at("stress").at("pressure");
  r["stress"] = m.at("stress").at("tensor");
  r["kinetic_pressure"] = m.at("stress").contains("kinetic_pressure")
                              ? m.at("stress").at("kinetic_pressure")
                              : nlohmann::json(nullptr);
  r["z"] = m.at("coordination").at("z");
  r["floater_fraction"] = m.at("coordination").at("floater_fraction");
  r["contacts"] = m.at("coordination").at("contacts");
  r["measurements"] = m;
}

}  // namespace

nlohmann::json result_json(const JobSpec& job, const RunOutcome& out,
                           const nlohmann::json& measurements) {
  nlohmann::json r;
  put_run_record(r, job, out);
  if (out.status == contract::ResultStatus::unstable) {
    r["unstable_step"] = out.unstable_step;
    r["unstable_cause"] = contract::name(out.unstable_cause);
    return r;  // nothing from a blown-up run is reported as a result
  }
  put_final_state(r, out);
  put_measured_scalars(r, measurements);
  return r;
}

nlohmann::json error_json(const nlohmann::json& job, const std::string& message,
                          const std::string& field) {
  nlohmann::json r = {{"job", job},
                      {"status", contract::name(contract::ResultStatus::error)},
                      {"message", message},
                      {"classification", nullptr},
                      {"engine_version", kVersion},
                      {"git_commit", kGitCommit}};
  if (!field.empty()) r["field"] = field;
  return r;
}

}  // namespace jamlab
