#pragma once
// Macroscopic stress of a packing (paper, section III.C.1), compression positive.
#include <Eigen/Core>
#include <nlohmann/json.hpp>
#include <optional>
#include <vector>

#include "measure/packing.hpp"

namespace jamlab::measure {

struct StressResult {
  double volume = 0;                       // box volume V = L^3 [m^3]
  Eigen::Matrix3d contact;                 // (1/V) sum_c branch_i (fn + ft)_j [Pa]
  double pressure = 0;                     // trace(contact) / 3 [Pa]
  std::optional<Eigen::Matrix3d> kinetic;  // (1/V) sum_p m v_i v_j [Pa], if velocities known
  std::optional<double> kinetic_pressure;  // trace(kinetic) / 3 [Pa]
};

StressResult measure_stress(const Packing& packing);

// Stress carried by each particle [Pa]: (1 / V_p) sum over its contacts of (1/2) branch (x)
// force, with V_p = 4/3 pi R_p^3 the undeformed volume. Both ends of a contact get the same
// half (branch and force both flip sign), so sum_p V_p sigma_p = V * contact stress.
std::vector<Eigen::Matrix3d> per_particle_stress(const Packing& packing);

// {"volume", "tensor", "pressure", "kinetic_tensor", "kinetic_pressure"}; kinetic ones null
// when the packing has no velocities or masses.
nlohmann::json to_json(const StressResult& stress);

// Row-major nested arrays.
nlohmann::json matrix_json(const Eigen::Matrix3d& m);

}  // namespace jamlab::measure
