#include "store/store.hpp"
#include "util/clock.hpp"

namespace jamlab::orch {
namespace {

std::optional<double> num(const nlohmann::json& j, const char* k) {
  if (j.contains(k) && j[k].is_number()) return j[k].get<double>();
  return std::nullopt;
}
std::optional<std::int64_t> integer(const nlohmann::json& j, const char* k) {
  if (j.contains(k) && j[k].is_number()) return static_cast<std::int64_t>(j[k].get<double>());
  return std::nullopt;
}
std::optional<std::string> str(const nlohmann::json& j, const char* k) {
  if (j.contains(k) && j[k].is_string()) return j[k].get<std::string>();
  return std::nullopt;
}

bool is_distribution(const nlohmann::json& v) {
  return v.is_object() && v.contains("edges") && v.contains("values") && v["edges"].is_array() &&
         v["values"].is_array();
}

// Walks result.measurements: {edges, values, counts} objects are distributions, numbers are
// scalars, other objects are namespaces ("force.normal"). The two inserts are prepared once
// per result: preparing one per row cost about 0.5 ms a job, on the path between one job and
// the next.
class MeasurementWriter {
 public:
  explicit MeasurementWriter(Db& db)
      : distribution_(
            db,
            "INSERT OR REPLACE INTO distributions(job_id, kind, edges, \"values\", counts)"
            " VALUES (?, ?, ?, ?, ?)"),
        scalar_(db, "INSERT OR REPLACE INTO measurements(job_id, name, value) VALUES (?, ?, ?)") {}

  void write(std::int64_t job_id, const nlohmann::json& m, const std::string& prefix) {
    for (auto it = m.begin(); it != m.end(); ++it) {
      std::string name = prefix.empty() ? it.key() : prefix + "." + it.key();
      const auto& v = it.value();
      if (is_distribution(v)) {
        distribution_.reset();
        distribution_.bind(1, job_id)
            .bind(2, name)
            .bind(3, v["edges"].dump())
            .bind(4, v["values"].dump())
            .bind(5, v.contains("counts") ? std::optional<std::string>(v["counts"].dump())
                                          : std::nullopt)
            .run();
      } else if (v.is_number()) {
        scalar_.reset();
        scalar_.bind(1, job_id).bind(2, name).bind(3, v.get<double>()).run();
      } else if (v.is_object()) {
        write(job_id, v, name);
      }
    }
  }

 private:
  Statement distribution_, scalar_;
};

}  // namespace

void Store::ingest_result(std::int64_t job_id, std::int64_t attempt_id, const nlohmann::json& r,
                          const std::string& text) {
  std::optional<std::int64_t> build;
  if (auto v = str(r, "engine_version"))
    build = register_build("worker", *v, str(r, "git_commit").value_or("unknown"));
  Statement(db_,
            "INSERT OR REPLACE INTO results(job_id, attempt_id, worker_build_id, status, message,"
            " classification, phi, box, pressure, kinetic_pressure, z, floater_fraction, contacts,"
            " kinetic_energy, rotational_kinetic_energy, max_overlap, max_overlap_ratio, steps,"
            " compression_steps, relax_steps, sim_time, dt, wall_time, particle_steps_per_second,"
            " raw, ingested_at) VALUES (?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?)")
      .bind(1, job_id)
      .bind(2, attempt_id)
      .bind(3, build)
      .bind(4, r["status"].get<std::string>())
      .bind(5, str(r, "message"))
      .bind(6, str(r, "classification"))
      .bind(7, num(r, "phi"))
      .bind(8, num(r, "box"))
      .bind(9, num(r, "pressure"))
      .bind(10, num(r, "kinetic_pressure"))
      .bind(11, num(r, "z"))
      .bind(12, num(r, "floater_fraction"))
      .bind(13, integer(r, "contacts"))
      .bind(14, num(r, "kinetic_energy"))
      .bind(15, num(r, "rotational_kinetic_energy"))
      .bind(16, num(r, "max_overlap"))
      .bind(17, num(r, "max_overlap_ratio"))
      .bind(18, integer(r, "steps"))
      .bind(19, integer(r, "compression_steps"))
      .bind(20, integer(r, "relax_steps"))
      .bind(21, num(r, "time"))
      .bind(22, num(r, "dt"))
      .bind(23, num(r, "wall_time"))
      .bind(24, num(r, "particle_steps_per_second"))
      .bind(25, text)
      .bind(26, now_iso())
      .run();
  if (r.contains("measurements") && r["measurements"].is_object())
    MeasurementWriter(db_).write(job_id, r["measurements"], "");
  event("result.ingested",
        {{"status", r["status"]},
         {"classification", r.value("classification", nlohmann::json())},
         {"phi", r.value("phi", nlohmann::json())},
         {"pressure", r.value("pressure", nlohmann::json())}},
        {.job = job_id, .attempt = attempt_id});
}

std::optional<ResultRow> Store::result(std::int64_t job_id) {
  Statement q(db_, "SELECT status, classification, phi, pressure, z FROM results WHERE job_id=?");
  q.bind(1, job_id);
  if (!q.step()) return std::nullopt;
  return ResultRow{q.text(0), q.opt_text(1), q.opt_real(2), q.opt_real(3), q.opt_real(4)};
}

}  // namespace jamlab::orch
