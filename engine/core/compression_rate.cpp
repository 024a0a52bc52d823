#include "core/compression_rate.hpp"

#include <cmath>
#include <stdexcept>

namespace jamlab {

const char* rate_unit_name(RateUnit u) {
  switch (u) {
    case RateUnit::kEdgeSpeed:
      return "m/s";
    case RateUnit::kStrainRate:
      return "1/s";
    case RateUnit::kDimensionless:
      return "dimensionless";
  }
  return "?";
}

RateUnit parse_rate_unit(const std::string& name) {
  for (RateUnit u : {RateUnit::kEdgeSpeed, RateUnit::kStrainRate, RateUnit::kDimensionless})
    if (name == rate_unit_name(u)) return u;
  throw std::invalid_argument("unknown rate unit \"" + name + "\"");
}

CompressionRate::CompressionRate(RateUnit unit, double rate, double t_ref, double mean_radius)
    : unit_(unit), rate_(rate), t_ref_(t_ref), diameter_(2 * mean_radius) {
  if (unit_ == RateUnit::kEdgeSpeed) speed_ = rate_;
  if (unit_ == RateUnit::kDimensionless) speed_ = rate_ * diameter_ / t_ref_;
}

double CompressionRate::edge_at(double anchor_edge, long long anchor_step, long long k,
                                double dt) const {
  const double steps = static_cast<double>(k - anchor_step);
  if (unit_ == RateUnit::kStrainRate) return anchor_edge * std::exp(-rate_ * dt * steps);
  // Same operation order as every edge-speed job run before rate units existed: same bits.
  return anchor_edge - speed_ * dt * steps;
}

RateReadings CompressionRate::at_edge(double edge) const {
  RateReadings r;
  if (unit_ == RateUnit::kStrainRate) {
    r.strain_rate = rate_;
    r.edge_speed = rate_ * edge;
  } else {
    r.edge_speed = speed_;
    r.strain_rate = edge > 0 ? speed_ / edge : 0;
  }
  r.dimensionless = unit_ == RateUnit::kDimensionless ? rate_ : r.edge_speed * t_ref_ / diameter_;
  return r;
}

}  // namespace jamlab
