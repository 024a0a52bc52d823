#include "exec/batch_script.hpp"

#include <fmt/format.h>

#include <stdexcept>

#include "exec/command_runner.hpp"

namespace jamlab::orch {

std::string batch_script_text(const std::filesystem::path& worker,
                              const std::filesystem::path& manifest, int threads,
                              const std::string& submitted_with) {
  // Like the local executor: --threads only when more than one is asked for.
  std::string threads_arg = threads > 1 ? fmt::format(" --threads {}", threads) : "";
  return fmt::format(
      R"sh(#!/bin/bash
# Written by jamlab (Slurm executor); one array task per attempt, listed in the manifest.
# Submitted with: {submitted}
set -u
manifest={manifest}
line=$(( ${{SLURM_ARRAY_TASK_ID:-0}} + 1 ))
IFS=$'\t' read -r out job < <(sed -n "${{line}}p" "$manifest")
if [ -z "${{out:-}}" ] || [ ! -d "$out" ]; then
  echo "jamlab: line $line of $manifest names no attempt directory (shared file system?)" >&2
  exit 4
fi
cd "$out" || exit 4
echo "${{SLURM_JOB_ID:-}} ${{SLURM_ARRAY_JOB_ID:-}} ${{SLURM_ARRAY_TASK_ID:-}} $(hostname)" > slurm-task
{worker} run "$job" --out "$out"{threads} >> "$out/worker.out" 2>> "$out/worker.err" &
pid=$!
# The walltime warning reaches this shell only; the worker checkpoints and exits 5 on USR1.
trap 'kill -USR1 "$pid" 2>/dev/null' USR1
while true; do
  wait "$pid"
  rc=$?
  # wait returns early when the trap runs; the worker (maybe a zombie until reaped) goes on.
  kill -0 "$pid" 2>/dev/null || break
done
exit "$rc"
)sh",
      fmt::arg("submitted", submitted_with), fmt::arg("manifest", shell_quote({manifest.string()})),
      fmt::arg("worker", shell_quote({worker.string()})), fmt::arg("threads", threads_arg));
}

std::string manifest_text(const std::vector<ManifestLine>& lines) {
  std::string out;
  for (const auto& l : lines) {
    for (const auto& p : {l.work_dir.string(), l.job_file.string()})
      if (p.find_first_of("\t\n") != std::string::npos)
        throw std::invalid_argument(
            fmt::format("path '{}' contains a tab or newline: cannot go into a Slurm manifest", p));
    out += l.work_dir.string() + "\t" + l.job_file.string() + "\n";
  }
  return out;
}

}  // namespace jamlab::orch
