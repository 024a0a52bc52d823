#include "measure/measure_all.hpp"

#include <cmath>
#include <numbers>

#include "measure/contact_number_distribution.hpp"
#include "measure/coordination.hpp"
#include "measure/force_distribution.hpp"
#include "measure/packing_checks.hpp"
#include "measure/participation.hpp"
#include "measure/plasticity.hpp"
#include "measure/radial_distribution.hpp"
#include "measure/stress.hpp"

namespace jamlab::measure {

namespace {

double volume_fraction(const Packing& p) {
  double solid = 0;
  for (double r : p.radius) solid += 4.0 / 3.0 * std::numbers::pi * r * r * r;
  return solid / (p.box * p.box * p.box);
}

nlohmann::json friction_json(double mu) {
  return std::isinf(mu) ? nlohmann::json("inf") : nlohmann::json(mu);
}

}  // namespace

nlohmann::json measure_all(const Packing& packing, const MeasureSettings& settings) {
  check_packing(packing);
  nlohmann::json j;
  j["particles"] = packing.size();
  j["box"] = packing.box;
  j["phi"] = volume_fraction(packing);
  j["friction"] = friction_json(packing.friction);

  nlohmann::json stress = to_json(measure_stress(packing));
  if (settings.per_particle_stress) {
    nlohmann::json pressures = nlohmann::json::array();
    for (const auto& sigma : per_particle_stress(packing)) pressures.push_back(sigma.trace() / 3);
    stress["per_particle_pressure"] = std::move(pressures);
  }
  j["stress"] = std::move(stress);
  j["coordination"] = to_json(measure_coordination(packing, settings.rattler_removal));
  j["contact_numbers"] = to_json(measure_contact_numbers(packing));
  j["forces"] = to_json(measure_force_distributions(packing, settings.forces));
  j["participation"] = to_json(measure_participation(packing));
  const auto plasticity =
      measure_plasticity(packing, settings.plasticity_bins, settings.sliding_tolerance);
  j["plasticity"] = plasticity ? to_json(*plasticity) : nlohmann::json(nullptr);
  const auto rdf = measure_rdf(packing, settings.rdf_rmax, settings.rdf_dr);
  j["rdf"] = rdf ? to_json(*rdf) : nlohmann::json(nullptr);
  j["settings"] = to_json(settings);
  return j;
}

}  // namespace jamlab::measure
