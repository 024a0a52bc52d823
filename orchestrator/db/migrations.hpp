#pragma once
// Schema migrations: the numbered files in schema/ are compiled into the binary, so a binary
// knows its own latest version and can refuse a database written by a newer one.
#include <string>
#include <vector>

#include "db/db.hpp"

namespace jamlab::orch {

struct Migration {
  int version;
  std::string name;
  std::string sql;
};

// The migrations embedded at build time, ascending by version.
const std::vector<Migration>& embedded_migrations();
int latest_schema_version();

// Current version of an open database (0 when empty).
int schema_version(Db& db);

// Applies the missing migrations, each in its own transaction together with its
// schema_migrations row. Throws DbError for a database newer than `migrations`.
void migrate(Db& db, const std::vector<Migration>& migrations = embedded_migrations());

}  // namespace jamlab::orch
