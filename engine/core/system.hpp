#pragma once
// The complete dynamical state of a run: what a checkpoint saves and what every compute reads.
#include <string>

#include "core/neighbour_list.hpp"
#include "core/particles.hpp"
#include "core/periodic_box.hpp"
#include "core/tangential_history.hpp"

namespace jamlab {

struct System {
  Particles particles;
  PeriodicBox box;
  NeighbourList list;
  TangentialHistory history;  // empty in frictionless scenes
  long long step = 0;
  double time = 0;  // simulated time [s]
  // The compression schedule is anchored at (anchor_edge, anchor_step) (CompressionRate), so a
  // run branched from a checkpoint follows exactly the boxes of an uninterrupted one.
  double anchor_edge = 0;  // [m]
  long long anchor_step = 0;
  bool forces_valid = false;  // force/torque arrays hold the forces of the current positions
  // Springs read from a checkpoint, waiting for the first neighbour-list build.
  std::vector<SpringRecord> pending_springs;

  double phi() const { return particles.solid_volume() / box.volume(); }
};

}  // namespace jamlab
