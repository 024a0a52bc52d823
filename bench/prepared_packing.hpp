#pragma once
// Benchmark scenes: packings compressed once and cached as checkpoints, so repeated benchmark
// runs time relaxation only.
#include <string>

#include "core/job.hpp"
#include "core/system.hpp"

namespace jamlab::bench {

struct Scene {
  std::string name;
  nlohmann::json job;  // the job that prepares the packing
};

Scene glass_beads(long long n, double mu, double phi);
Scene silicone_droplets(long long n, double phi);

// The packing at the end of the scene's compression, from the cache directory when present.
System prepared(const Scene& scene, const std::string& cache_dir, JobSpec* spec);

}  // namespace jamlab::bench
