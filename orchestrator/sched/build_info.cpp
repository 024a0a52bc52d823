#include "sched/build_info.hpp"

#include "jamlab/version.hpp"

namespace jamlab::orch {
const char* const kOrchVersion = jamlab::kVersion;
const char* const kOrchCommit = jamlab::kGitCommit;
const char* const kOrchCompiler = jamlab::kCompiler;
const char* const kOrchBuildType = jamlab::kBuildType;
const char* const kOrchFlags = JAMLAB_ORCH_FLAGS;
}  // namespace jamlab::orch
