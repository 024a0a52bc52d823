#include "control/trunk_branch.hpp"

#include <algorithm>
#include <filesystem>

#include "logic/bisection.hpp"
#include "store/bisection_store.hpp"
#include "study/job_builder.hpp"
#include "util/canonical_json.hpp"
#include "util/json_path.hpp"

namespace jamlab::orch {

std::vector<double> branch_marks(double lo, double hi, bool below_lo) {
  std::vector<double> marks;
  for (int i = below_lo ? -1 : 0; i < kBranchMarks; ++i)
    marks.push_back(round_phi(lo + (hi - lo) * i / kBranchMarks));
  return marks;
}

nlohmann::json trunk_spec(const nlohmann::json& probe_history_spec, const BisectionStage& b) {
  nlohmann::json j = job_at_phi(probe_history_spec, round_phi(b.hi));
  std::vector<double> marks = branch_marks(b.lo, b.hi, b.branch_lo);
  if (auto old = get_dotted(j, "protocol.checkpoint_phi"); old && old->is_array())
    for (const auto& m : *old)
      if (m.is_number()) marks.push_back(m.get<double>());
  std::sort(marks.begin(), marks.end());
  marks.erase(std::unique(marks.begin(), marks.end()), marks.end());
  set_dotted(j, "protocol.checkpoint_phi", marks);
  return canonicalize(j);
}

namespace {

// The listed checkpoint with the largest phi below the target (its phi is the state's actual
// phi, at or just above the mark).
const nlohmann::json* checkpoint_below(const nlohmann::json& raw, double phi) {
  if (!raw.is_object() || !raw.contains("checkpoints") || !raw["checkpoints"].is_array())
    return nullptr;
  const nlohmann::json* best = nullptr;
  for (const auto& c : raw["checkpoints"]) {
    if (!c.is_object() || !c.contains("phi") || !c["phi"].is_number() || !c.contains("path") ||
        !c["path"].is_string())
      continue;
    const double cphi = c["phi"].get<double>();
    if (cphi >= phi) continue;
    if (best && (*best)["phi"].get<double>() >= cphi) continue;
    best = &c;
  }
  return best;
}

}  // namespace

TrunkBranch branch_from_trunk(Store& store, const nlohmann::json& trunk, double phi) {
  TrunkBranch b;
  auto out = store.bisection_store().job_output(canonical_hash(trunk));
  if (!out || out->state != "done" || !out->raw || !out->work_dir) return b;
  b.trunk_job = out->job;
  const nlohmann::json raw = nlohmann::json::parse(*out->raw, nullptr, false);
  const nlohmann::json* best = checkpoint_below(raw, phi);
  if (!best) return b;
  std::filesystem::path file = (*best)["path"].get<std::string>();
  if (file.is_relative()) file = std::filesystem::path(*out->work_dir) / file;
  file = std::filesystem::absolute(file).lexically_normal();
  std::error_code ec;
  if (!std::filesystem::is_regular_file(file, ec)) {
    b.missing = file.string();
    return b;
  }
  b.start = nlohmann::json{{"kind", "checkpoint"}, {"path", file.string()}};
  b.detail = {{"phi", phi},
              {"trunk_job", b.trunk_job},
              {"checkpoint_phi", (*best)["phi"]},
              {"checkpoint_step", best->value("step", nlohmann::json())},
              {"path", file.string()}};
  return b;
}

nlohmann::json TrunkBranch::applied_to(nlohmann::json scratch) const {
  if (!start) return scratch;
  set_dotted(scratch, "protocol.start", *start);
  return canonicalize(scratch);
}

bool is_branched(const nlohmann::json& spec) {
  auto kind = get_dotted(spec, "protocol.start.kind");
  return kind && kind->is_string() && kind->get<std::string>() == "checkpoint";
}

}  // namespace jamlab::orch
