#include "measure/stress.hpp"

#include <numbers>

#include "measure/json_nullable.hpp"

namespace jamlab::measure {

namespace {

Eigen::Vector3d eigen(const Vec& v) {
  return {v[0], v[1], v[2]};
}

Eigen::Matrix3d contact_dyad(const Contact& c) {
  return eigen(c.branch) * (eigen(c.fn) + eigen(c.ft)).transpose();
}

}  // namespace

StressResult measure_stress(const Packing& packing) {
  StressResult r;
  r.volume = packing.box * packing.box * packing.box;
  Eigen::Matrix3d sum = Eigen::Matrix3d::Zero();
  for (const Contact& c : packing.contacts) sum += contact_dyad(c);
  r.contact = sum / r.volume;
  r.pressure = r.contact.trace() / 3;
  if (!packing.velocity.empty() && !packing.mass.empty()) {
    Eigen::Matrix3d k = Eigen::Matrix3d::Zero();
    for (std::size_t p = 0; p < packing.size(); ++p) {
      const Eigen::Vector3d v = eigen(packing.velocity[p]);
      k += packing.mass[p] * v * v.transpose();
    }
    r.kinetic = k / r.volume;
    r.kinetic_pressure = r.kinetic->trace() / 3;
  }
  return r;
}

std::vector<Eigen::Matrix3d> per_particle_stress(const Packing& packing) {
  std::vector<Eigen::Matrix3d> sigma(packing.size(), Eigen::Matrix3d::Zero());
  for (const Contact& c : packing.contacts) {
    const Eigen::Matrix3d half = 0.5 * contact_dyad(c);
    sigma[c.i] += half;
    sigma[c.j] += half;
  }
  for (std::size_t p = 0; p < packing.size(); ++p) {
    const double r = packing.radius[p];
    sigma[p] /= 4.0 / 3.0 * std::numbers::pi * r * r * r;
  }
  return sigma;
}

nlohmann::json matrix_json(const Eigen::Matrix3d& m) {
  nlohmann::json rows = nlohmann::json::array();
  for (int i = 0; i < 3; ++i) rows.push_back({m(i, 0), m(i, 1), m(i, 2)});
  return rows;
}

nlohmann::json to_json(const StressResult& s) {
  return {{"volume", s.volume},
          {"tensor", matrix_json(s.contact)},
          {"pressure", s.pressure},
          {"kinetic_tensor", s.kinetic ? matrix_json(*s.kinetic) : nlohmann::json(nullptr)},
          {"kinetic_pressure", nullable(s.kinetic_pressure)}};
}

}  // namespace jamlab::measure
