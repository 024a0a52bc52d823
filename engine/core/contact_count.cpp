#include "core/contact_count.hpp"

#include "core/touching_pairs.hpp"

namespace jamlab {

ContactCount count_contacts(const System& sys, std::vector<int>* per_particle) {
  const Particles& p = sys.particles;
  std::vector<int> local;
  std::vector<int>& z = per_particle ? *per_particle : local;
  z.assign(p.size(), 0);
  ContactCount c;
  for_each_touching_pair(sys, [&](const TouchingPair& t) { ++z[t.i], ++z[t.j], ++c.contacts; });
  for (int k : z) c.carriers += k > 0;
  c.z =
      c.carriers > 0 ? 2.0 * static_cast<double>(c.contacts) / static_cast<double>(c.carriers) : 0;
  c.floater_fraction =
      p.size() ? 1.0 - static_cast<double>(c.carriers) / static_cast<double>(p.size()) : 0;
  return c;
}

}  // namespace jamlab
