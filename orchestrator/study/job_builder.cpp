#include "study/job_builder.hpp"

#include "util/canonical_json.hpp"
#include "util/json_path.hpp"

namespace jamlab::orch {

HistorySpec make_history(const Study& study, const nlohmann::json& overrides, int replica) {
  HistorySpec h;
  h.spec = study.base;
  for (auto it = overrides.begin(); it != overrides.end(); ++it) {
    set_dotted(h.spec, it.key(), it.value());
    if (it.key() == "protocol.phi") continue;
    h.overrides[it.key()] = it.value();
    if (!h.label.empty()) h.label += " ";
    std::string v = it.value().is_string() ? it.value().get<std::string>() : it.value().dump();
    h.label += it.key().substr(it.key().find('.') + 1) + "=" + v;
  }
  if (auto phi = get_dotted(h.spec, "protocol.phi"); phi && phi->is_number())
    h.phi = phi->get<double>();
  erase_dotted(h.spec, "protocol.phi");
  if (!get_dotted(h.spec, "scene.seed")) {
    std::string base_hash = canonical_hash(h.spec);
    set_dotted(h.spec, "scene.seed", derive_seed(study.seed, base_hash, replica));
  }
  if (replica > 0)
    h.label += (h.label.empty() ? "" : " ") + std::string("replica=") + std::to_string(replica);
  if (h.label.empty()) h.label = "base";
  h.spec = canonicalize(h.spec);
  h.hash = canonical_hash(h.spec);
  return h;
}

nlohmann::json job_at_phi(const nlohmann::json& history_spec, double phi) {
  nlohmann::json j = history_spec;
  set_dotted(j, "protocol.phi", phi);
  return canonicalize(j);
}

}  // namespace jamlab::orch

namespace jamlab::orch {

nlohmann::json probe_history(const Stage& stage, nlohmann::json history_spec) {
  if (stage.kind != "bisection" || !stage.bisection.stop_when_certain) return history_spec;
  set_dotted(history_spec, "protocol.relax.stop_when_certain", true);
  if (stage.bisection.certain_horizon > 0)
    set_dotted(history_spec, "protocol.relax.certain_horizon", stage.bisection.certain_horizon);
  return canonicalize(history_spec);
}

}  // namespace jamlab::orch
