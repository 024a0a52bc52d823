#include "core/particles.hpp"

#include <algorithm>
#include <numbers>

namespace jamlab {

void Particles::set_masses(double density) {
  for (std::size_t i = 0; i < size(); ++i) {
    const double r = radius[i];
    mass[i] = density * (4.0 / 3.0) * std::numbers::pi * r * r * r;
    inv_mass[i] = 1.0 / mass[i];
    if (rotational()) inv_inertia[i] = 1.0 / (0.4 * mass[i] * r * r);
  }
}

double Particles::solid_volume() const {
  double v = 0;
  for (double r : radius) v += (4.0 / 3.0) * std::numbers::pi * r * r * r;
  return v;
}

double Particles::max_radius() const {
  return *std::max_element(radius.begin(), radius.end());
}
double Particles::min_radius() const {
  return *std::min_element(radius.begin(), radius.end());
}

}  // namespace jamlab
