#include "measure/measure_settings.hpp"

#include <cmath>
#include <functional>
#include <map>
#include <string>

#include "contract/worker_errors.hpp"
#include "measure/json_nullable.hpp"

namespace jamlab::measure {

namespace {

constexpr int kMaxBins = 1000000;

using Handler = std::function<void(const std::string& path, const nlohmann::json& value)>;

// Dispatches every key of `object` to its handler; anything else is an error.
void read_object(const nlohmann::json& object, const std::string& path,
                 const std::map<std::string, Handler>& handlers) {
  if (object.is_null()) return;
  if (!object.is_object())
    throw InputError(path,
                     "must be an object, got " +
                         object.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace));
  for (const auto& [key, value] : object.items()) {
    const auto it = handlers.find(key);
    const std::string child = field_path(path, key);
    if (it == handlers.end()) {
      std::string known;
      for (const auto& [name, handler] : handlers) known += (known.empty() ? "" : ", ") + name;
      throw InputError(child,
                       "unknown key (known: " + known + "), value " +
                           value.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace));
    }
    it->second(child, value);
  }
}

Handler bins_field(int& target) {
  return [&target](const std::string& path, const nlohmann::json& v) {
    if (!v.is_number_integer() || v.get<long long>() < 1 || v.get<long long>() > kMaxBins) {
      throw InputError(path, "must be an integer in [1, " + std::to_string(kMaxBins) + "], got " +
                                 v.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace));
    }
    target = v.get<int>();
  };
}

double positive_number(const std::string& path, const nlohmann::json& v) {
  if (!v.is_number() || !(v.get<double>() > 0) || !std::isfinite(v.get<double>())) {
    throw InputError(path, "must be a positive finite number, got " +
                               v.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace));
  }
  return v.get<double>();
}

Handler positive_field(double& target) {
  return [&target](const std::string& path, const nlohmann::json& v) {
    target = positive_number(path, v);
  };
}

Handler optional_positive_field(std::optional<double>& target) {
  return [&target](const std::string& path, const nlohmann::json& v) {
    if (v.is_null()) {
      target.reset();
    } else {
      target = positive_number(path, v);
    }
  };
}

Handler bool_field(bool& target) {
  return [&target](const std::string& path, const nlohmann::json& v) {
    if (!v.is_boolean())
      throw InputError(path, "must be true or false, got " +
                                 v.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace));
    target = v.get<bool>();
  };
}

}  // namespace

MeasureSettings parse_measure_settings(const nlohmann::json& block) {
  MeasureSettings s;
  ForceHistogramSettings& f = s.forces;
  read_object(
      block, "measure",
      {{"forces",
        [&](const std::string& path, const nlohmann::json& v) {
          read_object(v, path,
                      {{"linear_bins", bins_field(f.linear_bins)},
                       {"linear_max", optional_positive_field(f.linear_max)},
                       {"log_bins", bins_field(f.log_bins)},
                       {"log_min", optional_positive_field(f.log_min)},
                       {"log_max", optional_positive_field(f.log_max)}});
          if (f.log_min && f.log_max && !(*f.log_max > *f.log_min)) {
            throw InputError(
                path + ".log_max",
                "must exceed log_min = " +
                    nlohmann::json(*f.log_min)
                        .dump(-1, ' ', false, nlohmann::json::error_handler_t::replace) +
                    ", got " +
                    nlohmann::json(*f.log_max)
                        .dump(-1, ' ', false, nlohmann::json::error_handler_t::replace));
          }
        }},
       {"plasticity",
        [&](const std::string& path, const nlohmann::json& v) {
          read_object(
              v, path,
              {{"bins", bins_field(s.plasticity_bins)},
               {"sliding_tolerance", [&](const std::string& p, const nlohmann::json& t) {
                  if (!t.is_number() || !(t.get<double>() >= 0) || !(t.get<double>() < 0.5)) {
                    throw InputError(
                        p, "must be a number in [0, 0.5), got " +
                               t.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace));
                  }
                  s.sliding_tolerance = t.get<double>();
                }}});
        }},
       {"rdf",
        [&](const std::string& path, const nlohmann::json& v) {
          read_object(v, path,
                      {{"rmax", positive_field(s.rdf_rmax)}, {"dr", positive_field(s.rdf_dr)}});
          if (s.rdf_rmax / s.rdf_dr > kMaxBins) {
            throw InputError(
                path + ".dr",
                "gives more than " + std::to_string(kMaxBins) + " bins for rmax = " +
                    nlohmann::json(s.rdf_rmax)
                        .dump(-1, ' ', false, nlohmann::json::error_handler_t::replace) +
                    ", got " +
                    nlohmann::json(s.rdf_dr).dump(-1, ' ', false,
                                                  nlohmann::json::error_handler_t::replace));
          }
          if (s.rdf_dr > s.rdf_rmax) {
            throw InputError(
                path + ".dr",
                "must not exceed rmax = " +
                    nlohmann::json(s.rdf_rmax)
                        .dump(-1, ' ', false, nlohmann::json::error_handler_t::replace) +
                    ", got " +
                    nlohmann::json(s.rdf_dr).dump(-1, ' ', false,
                                                  nlohmann::json::error_handler_t::replace));
          }
        }},
       {"coordination",
        [&](const std::string& path, const nlohmann::json& v) {
          read_object(v, path, {{"rattler_removal", bool_field(s.rattler_removal)}});
        }},
       {"stress", [&](const std::string& path, const nlohmann::json& v) {
          read_object(v, path, {{"per_particle", bool_field(s.per_particle_stress)}});
        }}});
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
