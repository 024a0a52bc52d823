#include "measure/measure_settings.hpp"

#include <string>

#include "contract/json_fields.hpp"
#include "measure/json_nullable.hpp"

namespace jamlab::measure {

namespace {

constexpr int kMaxBins = 1000000;

// An optional bound: absent keeps the default, null clears it, a number must be positive.
void optional_positive(JsonFields& f, const std::string& key, std::optional<double>& target) {
  if (!f.has(key)) return;
  if (f.raw(key).is_null()) {
    target.reset();
    return;
  }
  target = f.maybe_number(key, Range::positive());
}

void parse_forces(JsonFields f, ForceHistogramSettings& out) {
  out.linear_bins = static_cast<int>(f.integer("linear_bins", out.linear_bins, 1, kMaxBins));
  optional_positive(f, "linear_max", out.linear_max);
  out.log_bins = static_cast<int>(f.integer("log_bins", out.log_bins, 1, kMaxBins));
  optional_positive(f, "log_min", out.log_min);
  optional_positive(f, "log_max", out.log_max);
  if (out.log_min && out.log_max && !(*out.log_max > *out.log_min))
    f.problem("log_max", "must exceed log_min = " + describe(*out.log_min) + ", got " +
                             describe(*out.log_max));
  f.finish();
}

void parse_rdf(JsonFields f, MeasureSettings& s) {
  s.rdf_rmax = f.number("rmax", s.rdf_rmax, Range::positive());
  s.rdf_dr = f.number("dr", s.rdf_dr, Range::positive());
  if (s.rdf_rmax / s.rdf_dr > kMaxBins)
    f.problem("dr", "gives more than " + std::to_string(kMaxBins) +
                        " bins for rmax = " + describe(s.rdf_rmax) + ", got " + describe(s.rdf_dr));
  if (s.rdf_dr > s.rdf_rmax)
    f.problem("dr",
              "must not exceed rmax = " + describe(s.rdf_rmax) + ", got " + describe(s.rdf_dr));
  f.finish();
}

}  // namespace

MeasureSettings parse_measure_settings(const nlohmann::json& block) {
  MeasureSettings s;
  if (block.is_null()) return s;
  JsonFields m(block, "measure", "measure");
  parse_forces(m.object("forces"), s.forces);
  JsonFields plasticity = m.object("plasticity");
  s.plasticity_bins = static_cast<int>(plasticity.integer("bins", s.plasticity_bins, 1, kMaxBins));
  s.sliding_tolerance =
      plasticity.number("sliding_tolerance", s.sliding_tolerance, Range{0, 0.5, false, true});
  plasticity.finish();
  parse_rdf(m.object("rdf"), s);
  JsonFields coordination = m.object("coordination");
  s.rattler_removal = coordination.boolean("rattler_removal", s.rattler_removal);
  coordination.finish();
  JsonFields stress = m.object("stress");
  s.per_particle_stress = stress.boolean("per_particle", s.per_particle_stress);
  stress.finish();
  m.finish();
  m.throw_if_failed();
  return s;
}

nlohmann::json to_json(const MeasureSettings& s) {
  return {{"forces",
           {{"linear_bins", s.forces.linear_bins},
            {"linear_max", nullable(s.forces.linear_max)},
            {"log_bins", s.forces.log_bins},
            {"log_min", nullable(s.forces.log_min)},
            {"log_max", nullable(s.forces.log_max)}}},
          {"plasticity", {{"bins", s.plasticity_bins}, {"sliding_tolerance", s.sliding_tolerance}}},
          {"rdf", {{"rmax", s.rdf_rmax}, {"dr", s.rdf_dr}}},
          {"coordination", {{"rattler_removal", s.rattler_removal}}},
          {"stress", {{"per_particle", s.per_particle_stress}}}};
}

}  // namespace jamlab::measure
