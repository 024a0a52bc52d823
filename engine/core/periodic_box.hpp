#pragma once
// Cubic periodic box [0, L)^3 with the minimum image convention.
#include <cmath>

#include "core/vec3.hpp"

namespace jamlab {

struct PeriodicBox {
  double edge = 1;  // L [m]

  double volume() const { return edge * edge * edge; }

  // Shortest periodic image of a separation; valid for |d| < 1.5 L per component.
  Vec3 minimum_image(Vec3 d) const {
    const double inv = 1.0 / edge;
    d.x -= edge * std::nearbyint(d.x * inv);
    d.y -= edge * std::nearbyint(d.y * inv);
    d.z -= edge * std::nearbyint(d.z * inv);
    return d;
  }

  static double wrap1(double x, double l) {
    if (x >= l) x -= l;
    if (x < 0) x += l;
    if (x >= l || x < 0) x -= l * std::floor(x / l);  // rare: moved more than one box
    if (x >= l) x = 0;                                // floor rounding at the upper edge
    return x;
  }
  Vec3 wrap(const Vec3& p) const { return {wrap1(p.x, edge), wrap1(p.y, edge), wrap1(p.z, edge)}; }
};

}  // namespace jamlab
