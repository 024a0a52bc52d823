#include "cli/open_database.hpp"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include "db/migrations.hpp"

namespace jamlab::orch {

std::unique_ptr<Db> open_database(const std::filesystem::path& file, bool must_exist) {
  if (must_exist && !std::filesystem::exists(file))
    throw DbError(fmt::format("{}: no such database", file.string()));
  auto db = std::make_unique<Db>(file);
  migrate(*db);
  return db;
}

std::unique_ptr<Db> open_existing_or_log(const std::filesystem::path& file) {
  try {
    return open_database(file, true);
  } catch (const DbError& e) {
    spdlog::error("{}", e.what());
    return nullptr;
  }
}

}  // namespace jamlab::orch
