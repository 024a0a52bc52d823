#pragma once
// Particle state as arrays of vectors (structure of arrays at the level of quantities).
// Rotational arrays are empty in frictionless scenes: they cost neither memory nor loop time.
#include <cstddef>
#include <vector>

#include "core/vec3.hpp"

namespace jamlab {

struct Particles {
  std::vector<Vec3> pos;       // centres [m], wrapped into the box
  std::vector<Vec3> vel;       // [m/s]
  std::vector<Vec3> force;     // total force of the last evaluation, damping included [N]
  std::vector<double> radius;  // [m]
  std::vector<double> mass;    // [kg]
  std::vector<double> inv_mass;
  // Present only when the scene has tangential forces.
  std::vector<Vec3> omega;          // angular velocity [rad/s]
  std::vector<Vec3> torque;         // [N m]
  std::vector<double> inv_inertia;  // 1 / ((2/5) m R^2) [1/(kg m^2)]

  std::size_t size() const { return pos.size(); }
  bool rotational() const { return !omega.empty(); }

  void resize(std::size_t n, bool with_rotation) {
    pos.resize(n), vel.resize(n), force.resize(n), radius.resize(n), mass.resize(n),
        inv_mass.resize(n);
    if (with_rotation) omega.resize(n), torque.resize(n), inv_inertia.resize(n);
  }
  // Fills the derived arrays from radius and density [kg/m^3].
  void set_masses(double density);
  double solid_volume() const;  // sum of (4/3) pi R^3 [m^3]
  double max_radius() const;
  double min_radius() const;
};

}  // namespace jamlab
