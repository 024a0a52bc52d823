#pragma once
// A read-only snapshot of a packing: what every measurement needs and nothing more.
// The engine fills it at the end of a run; `jamlab-worker analyze` fills it from the files
// a run wrote (final.extxyz + contacts.csv). All quantities in SI units.
#include <array>
#include <cstdint>
#include <limits>
#include <vector>

namespace jamlab::measure {

using Vec = std::array<double, 3>;

struct Contact {
  std::int64_t i = 0;  // particle index (0-based, row in Packing::position)
  std::int64_t j = 0;  // particle index, j != i
  Vec branch{};        // x_i - x_j under the minimum image convention [m]
  double overlap = 0;  // xi = (R_i + R_j - |branch|) / 2, the paper's half overlap [m]
  Vec fn{};            // normal force on i exerted by j [N]
  Vec ft{};            // tangential force on i exerted by j [N] (zero when frictionless)
};

struct Packing {
  double box = 0;                 // cubic periodic box edge L [m]
  std::vector<Vec> position;      // particle centres in [0, L) [m]
  std::vector<Vec> velocity;      // [m/s] (may be empty: kinetic stress is then skipped)
  std::vector<double> radius;     // undeformed radii [m]
  std::vector<double> mass;       // [kg] (may be empty together with velocity)
  std::vector<Contact> contacts;  // each touching pair once (overlap > 0)
  // Friction coefficient of the scene: 0 frictionless, +infinity for mu = infinity.
  double friction = 0;

  std::size_t size() const { return position.size(); }
  bool frictional() const { return friction > 0; }
};

}  // namespace jamlab::measure
