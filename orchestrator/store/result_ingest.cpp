#include "contract/result_columns.hpp"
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
// per result rather than once per row: this is on the path between one job and the next.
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

// INSERT INTO results with one named parameter per column of contract::kResultColumns, each
// bound from its result.json field by name: the table, not a position, says where a field goes.
class ResultInsert {
 public:
  explicit ResultInsert(Db& db) : stmt_(db, sql()) {}

  void run(std::int64_t job_id, std::int64_t attempt_id, std::optional<std::int64_t> build,
           const nlohmann::json& r, const std::string& text) {
    stmt_.bind(":job_id", job_id)
        .bind(":attempt_id", attempt_id)
        .bind(":worker_build_id", build)
        .bind(":raw", text)
        .bind(":ingested_at", now_iso());
    for (const auto& c : contract::kResultColumns) {
      const std::string p = std::string(":") + c.column;
      switch (c.type) {
        case contract::ColumnType::text:
          stmt_.bind(p, str(r, c.field));
          break;
        case contract::ColumnType::real:
          stmt_.bind(p, num(r, c.field));
          break;
        case contract::ColumnType::integer:
          stmt_.bind(p, integer(r, c.field));
          break;
      }
    }
    stmt_.run();
  }

 private:
  static std::string sql() {
    std::string cols = "job_id, attempt_id, worker_build_id, raw, ingested_at";
    std::string vals = ":job_id, :attempt_id, :worker_build_id, :raw, :ingested_at";
    for (const auto& c : contract::kResultColumns) {
      cols += std::string(", ") + c.column;
      vals += std::string(", :") + c.column;
    }
    return "INSERT OR REPLACE INTO results(" + cols + ") VALUES (" + vals + ")";
  }
  Statement stmt_;
};

}  // namespace

void Store::ingest_result(std::int64_t job_id, std::int64_t attempt_id, const nlohmann::json& r,
                          const std::string& text) {
  std::optional<std::int64_t> build;
  if (auto v = str(r, "engine_version"))
    build = register_build("worker", *v, str(r, "git_commit").value_or("unknown"));
  ResultInsert(db_).run(job_id, attempt_id, build, r, text);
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
