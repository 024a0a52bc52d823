#pragma once
// The packing as the measurements see it: particles plus one record per touching pair with
// its normal and tangential force. A read-only compute over the system.
#include <limits>

#include "core/integrator.hpp"
#include "core/system.hpp"
#include "core/touching_pairs.hpp"
#include "measure/packing.hpp"

namespace jamlab {

template <class Law>
measure::Packing snapshot(const System& sys, const Law& law, double friction) {
  const Particles& p = sys.particles;
  measure::Packing pk;
  pk.box = sys.box.edge;
  pk.friction = friction;
  const std::size_t n = p.size();
  pk.position.resize(n), pk.velocity.resize(n), pk.radius = p.radius, pk.mass = p.mass;
  for (std::size_t i = 0; i < n; ++i) {
    pk.position[i] = {p.pos[i].x, p.pos[i].y, p.pos[i].z};
    pk.velocity[i] = {p.vel[i].x, p.vel[i].y, p.vel[i].z};
  }
  for_each_touching_pair(sys, [&](const TouchingPair& t) {
    const Vec3 fn = t.branch * (law.normal(t.overlap, t.r_eff) / t.distance);
    measure::Contact c;
    c.i = static_cast<std::int64_t>(t.i);
    c.j = t.j;
    c.branch = {t.branch.x, t.branch.y, t.branch.z};
    c.overlap = t.overlap;
    c.fn = {fn.x, fn.y, fn.z};
    if constexpr (Law::kTangential) {
      const Vec3& s = sys.history.spring[t.entry];
      c.ft = {s.x, s.y, s.z};
    }
    pk.contacts.push_back(c);
  });
  return pk;
}

}  // namespace jamlab

namespace jamlab {

// The step report of the current state without advancing anything (tangential springs are
// read, not updated): what a run started from a checkpoint knows before its first step.
template <class Law>
StepReport observe_state(const System& sys, const Law& law) {
  const measure::Packing pk = snapshot(sys, law, 0.0);
  StepReport r;
  for (const measure::Contact& c : pk.contacts) {
    const double f[3] = {c.fn[0] + c.ft[0], c.fn[1] + c.ft[1], c.fn[2] + c.ft[2]};
    for (int a = 0; a < 3; ++a) r.tally.virial_trace += c.branch[a] * f[a];
    const double ri = sys.particles.radius[c.i], rj = sys.particles.radius[c.j];
    r.tally.max_overlap = std::max(r.tally.max_overlap, c.overlap);
    r.tally.max_overlap_ratio = std::max(r.tally.max_overlap_ratio, c.overlap / std::min(ri, rj));
    ++r.tally.contacts;
  }
  const Particles& p = sys.particles;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double v2 = dot(p.vel[i], p.vel[i]);
    r.kinetic += 0.5 * p.mass[i] * v2;
    r.max_speed2 = std::max(r.max_speed2, v2);
    if (p.rotational()) r.rotational += 0.5 * dot(p.omega[i], p.omega[i]) / p.inv_inertia[i];
  }
  return r;
}

}  // namespace jamlab

namespace jamlab {

// Elastic energy stored in the contacts, sum of U(xi) [J] (read-only).
template <class Law>
double contact_energy(const System& sys, const Law& law) {
  double u = 0;
  for_each_touching_pair(sys, [&](const TouchingPair& t) { u += law.energy(t.overlap, t.r_eff); });
  return u;
}

}  // namespace jamlab
