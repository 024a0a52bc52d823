#pragma once
// This binary's build, recorded in the builds table (values from CMake).
namespace jamlab::orch {
extern const char* const kOrchVersion;
extern const char* const kOrchCommit;
extern const char* const kOrchCompiler;
extern const char* const kOrchBuildType;
extern const char* const kOrchFlags;
}  // namespace jamlab::orch
