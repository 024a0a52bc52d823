#pragma once
#include <filesystem>
#include <nlohmann/json.hpp>

#include "study/study.hpp"
#include "study/study_error.hpp"

namespace jamlab::orch {

// Validates everything before anything runs; throws StudyError listing every problem.
Study parse_study(const nlohmann::json& j);
Study load_study(const std::filesystem::path& file);

}  // namespace jamlab::orch
