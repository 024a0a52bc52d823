#pragma once
// The compression rate of the paper's protocol (Sec. III.B, "constant compression rate gamma")
// in the three units a study may give it, and the box-edge schedule it implies.
//
// Table I gives gamma in m/s, which read as a box-edge speed puts the paper's slowest granular
// rates near the glass shear-wave speed; read as a strain rate they are quasi-static. jamlab
// keeps both readings and a material-independent one (docs/rate-unit.md):
//   edge_speed     gamma = -dL/dt [m/s], constant (the default, and every job before units)
//   strain_rate    eps = -(dL/dt) / L [1/s], constant: L(t) = L0 exp(-eps t)
//   dimensionless  g = gamma t_ref / (2R): the edge moves one mean diameter per t_ref / g,
//                  at constant speed
#include <string>

namespace jamlab {

enum class RateUnit { kEdgeSpeed, kStrainRate, kDimensionless };

const char* rate_unit_name(RateUnit u);             // "m/s" | "1/s" | "dimensionless"
RateUnit parse_rate_unit(const std::string& name);  // throws std::invalid_argument

// One rate in all three units, evaluated at a given box edge (the strain rate of a constant
// speed, and the speed of a constant strain rate, change as the box shrinks).
struct RateReadings {
  double edge_speed = 0;     // [m/s]
  double strain_rate = 0;    // [1/s]
  double dimensionless = 0;  // gamma t_ref / (2R)
};

// `rate` in `unit`; t_ref [s] and the mean radius [m] of the scene.
class CompressionRate {
 public:
  CompressionRate(RateUnit unit, double rate, double t_ref, double mean_radius);

  // Box edge [m] at step k of a schedule anchored at (anchor_edge, anchor_step) with time step
  // dt [s]. Anchoring makes a run branched from a checkpoint follow the same boxes as an
  // uninterrupted one, bit for bit.
  double edge_at(double anchor_edge, long long anchor_step, long long k, double dt) const;

  RateReadings at_edge(double edge) const;
  RateUnit unit() const { return unit_; }

 private:
  RateUnit unit_;
  double rate_;       // as given, in unit_
  double t_ref_;      // [s]
  double diameter_;   // 2R [m]
  double speed_ = 0;  // edge speed [m/s] for the constant-speed units
};

}  // namespace jamlab
