#pragma once
// output.dump_every: the run as a multi-frame extended XYZ file (trajectory.extxyz) that OVITO
// plays as a movie: one frame every `every` steps, the first and the last state included.
// Positions, radii and velocities at full precision; the box of each frame in its Lattice.
#include <cstdio>
#include <string>

#include "core/system.hpp"

namespace jamlab {

class TrajectoryDump {
 public:
  // every = 0: off, nothing is written.
  TrajectoryDump(const std::string& path, long long every);
  ~TrajectoryDump();
  TrajectoryDump(const TrajectoryDump&) = delete;
  TrajectoryDump& operator=(const TrajectoryDump&) = delete;

  bool due(long long step) const { return every_ > 0 && step % every_ == 0; }
  void write(const System& sys);
  // The final state, unless the last frame already is it.
  void finish(const System& sys);

 private:
  std::FILE* file_ = nullptr;
  long long every_;
  long long last_ = -1;
};

}  // namespace jamlab
