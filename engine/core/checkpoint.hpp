#pragma once
// Binary checkpoints: the full dynamical state (positions, velocities, angular velocities,
// forces and torques of the last evaluation, tangential springs keyed by particle ids, box,
// step, time, compression anchor). Forces are saved rather than recomputed because
// recomputing would advance the incremental tangential springs a second time.
// No random numbers are drawn after the initial configuration, so no generator state is needed.
//
// Layout (little-endian, doubles as IEEE-754): "JAMLABCK", u32 version, u64 N, u8 rotational,
// i64 step, f64 time, f64 edge, f64 anchor_edge, i64 anchor_step, f64 dt,
// u64 job-json length + bytes, then per-particle arrays, then u64 spring count and records,
// then u64 FNV-1a checksum of everything before it.
#include <string>

#include "core/system.hpp"

namespace jamlab {

struct CheckpointMeta {
  double dt = 0;         // time step the state was integrated with [s]
  std::string job_json;  // the resolved job that wrote it
};

void write_checkpoint(const std::string& path, const System& sys, const CheckpointMeta& meta);
// Throws std::runtime_error on a truncated, corrupt or foreign file.
System read_checkpoint(const std::string& path, CheckpointMeta* meta = nullptr);

}  // namespace jamlab
