#pragma once
// The bash script every Slurm array task runs: it finds its attempt in a manifest (one line
// per array index: work dir, job file), runs the worker there, and forwards the walltime
// warning (USR1, sent to the batch shell by --signal=B:USR1@N) to the worker, which
// checkpoints and exits 5. The script exits with the worker's exit code.
#include <filesystem>
#include <string>
#include <vector>

namespace jamlab::orch {

struct ManifestLine {
  std::filesystem::path work_dir;
  std::filesystem::path job_file;
};

std::string batch_script_text(const std::filesystem::path& worker,
                              const std::filesystem::path& manifest, int threads,
                              const std::string& submitted_with);

// Throws std::invalid_argument for paths with a tab or newline (they would split the line).
std::string manifest_text(const std::vector<ManifestLine>& lines);

}  // namespace jamlab::orch
