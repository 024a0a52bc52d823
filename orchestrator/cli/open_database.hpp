#pragma once
#include <filesystem>
#include <memory>

#include "db/db.hpp"

namespace jamlab::orch {

// Opens and migrates; `must_exist` for the read-side commands, which should not leave an
// empty file behind a typo.
std::unique_ptr<Db> open_database(const std::filesystem::path& file, bool must_exist);

}  // namespace jamlab::orch
