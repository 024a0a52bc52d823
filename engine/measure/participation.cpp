#include "measure/participation.hpp"

#include <vector>

#include "measure/json_nullable.hpp"
#include "measure/vec_norm.hpp"

namespace jamlab::measure {

ParticipationResult measure_participation(const Packing& packing) {
  ParticipationResult r;
  r.contacts = static_cast<std::int64_t>(packing.contacts.size());
  std::vector<double> f;
  f.reserve(packing.contacts.size());
  double total = 0;
  for (const Contact& c : packing.contacts) {
    f.push_back(norm({c.fn[0] + c.ft[0], c.fn[1] + c.ft[1], c.fn[2] + c.ft[2]}));
    total += f.back();
  }
  if (!(total > 0)) return r;
  double sum_q2 = 0;
  for (double fi : f) {
    const double q = fi / total;
    sum_q2 += q * q;
  }
  r.gamma = 1 / (static_cast<double>(r.contacts) * sum_q2);
  return r;
}

nlohmann::json to_json(const ParticipationResult& r) {
  return {{"contacts", r.contacts}, {"gamma", nullable(r.gamma)}};
}

}  // namespace jamlab::measure
