#pragma once
// Before a study runs, `jamlab-worker validate` checks one job per combination of every grid
// and bisection stage, so a typo in a scene field is reported up front, with the stage's JSON
// path, instead of as a failed job an hour later.
#include <filesystem>
#include <string>
#include <vector>

#include "study/study.hpp"

namespace jamlab::orch {

// Problems as "stages[i].cases[k]: worker: <its message>"; empty when all is well.
std::vector<std::string> preflight_jobs(const Study& study, const std::filesystem::path& worker,
                                        const std::filesystem::path& scratch, int limit = 200);

}  // namespace jamlab::orch
