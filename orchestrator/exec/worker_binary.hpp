#pragma once
// The worker a study runs is a content-addressed copy kept beside its database
// (DB-stem-bin/jamlab-worker-<sha256 prefix>): rebuilding build/bin while a study runs then
// neither breaks the workers that start next (a half-written binary exits 127) nor silently
// swaps the binary within a history; a later run that brings a new build adds a second copy,
// and the attempts record which one ran (attempts.worker_sha).
#include <filesystem>
#include <string>

namespace jamlab::orch {

struct WorkerBinary {
  std::filesystem::path path;  // the copy to execute
  std::string sha256;          // of its bytes, 64 hex digits
};

// Copies `worker` into `dir` under its content hash unless that copy exists (write to a
// temporary name, make it executable, fsync, rename). Throws std::runtime_error naming the file.
WorkerBinary stage_worker_binary(const std::filesystem::path& worker,
                                 const std::filesystem::path& dir);

}  // namespace jamlab::orch
