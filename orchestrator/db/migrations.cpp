#include "db/migrations.hpp"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include "util/sha256.hpp"

namespace jamlab::orch {

int latest_schema_version() {
  const auto& m = embedded_migrations();
  return m.empty() ? 0 : m.back().version;
}

static void ensure_migrations_table(Db& db) {
  db.exec(
      "CREATE TABLE IF NOT EXISTS schema_migrations ("
      " version INTEGER PRIMARY KEY, name TEXT NOT NULL, checksum TEXT NOT NULL,"
      " applied_at TEXT NOT NULL DEFAULT (strftime('%Y-%m-%dT%H:%M:%fZ','now')))");
}

int schema_version(Db& db) {
  Statement exists(db,
                   "SELECT 1 FROM sqlite_master WHERE type='table' AND name='schema_migrations'");
  if (!exists.step()) return 0;
  Statement s(db, "SELECT COALESCE(MAX(version), 0) FROM schema_migrations");
  s.step();
  return static_cast<int>(s.int64(0));
}

void migrate(Db& db, const std::vector<Migration>& migrations) {
  int known = migrations.empty() ? 0 : migrations.back().version;
  int current = schema_version(db);
  if (current > 0) {
    // An applied migration edited afterwards means databases of the same version differ.
    Statement q(db, "SELECT version, name, checksum FROM schema_migrations");
    while (q.step())
      for (const auto& m : migrations)
        if (m.version == q.int64(0) && sha256_hex(m.sql) != q.text(2))
          spdlog::warn(
              "schema/{} differs from the version applied to {}; edit schema by adding "
              "a new migration, never by changing an applied one",
              m.name, db.file().string());
  }
  // An up-to-date database is only read: `jamlab status` next to a running study writes nothing.
  if (current == known && current > 0) return;
  if (current == 0) {
    Transaction tx(db);
    ensure_migrations_table(db);
    tx.commit();
  }
  if (current > known)
    throw DbError(
        fmt::format("database {} has schema version {}, newer than this jamlab knows (version {}); "
                    "use a newer jamlab for it",
                    db.file().string(), current, known));
  for (const auto& m : migrations) {
    // Re-read inside the write lock: another process may have migrated meanwhile.
    Transaction tx(db);
    if (m.version <= schema_version(db)) continue;
    db.exec(m.sql);
    Statement(db, "INSERT INTO schema_migrations(version, name, checksum) VALUES (?, ?, ?)")
        .bind(1, m.version)
        .bind(2, m.name)
        .bind(3, sha256_hex(m.sql))
        .run();
    tx.commit();
  }
}

}  // namespace jamlab::orch
