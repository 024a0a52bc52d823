#include "cli/open_database.hpp"

#include <fmt/format.h>

#include "db/migrations.hpp"

namespace jamlab::orch {

std::unique_ptr<Db> open_database(const std::filesystem::path& file, bool must_exist) {
  if (must_exist && !std::filesystem::exists(file))
    throw DbError(fmt::format("{}: no such database", file.string()));
  auto db = std::make_unique<Db>(file);
  migrate(*db);
  return db;
}

}  // namespace jamlab::orch
