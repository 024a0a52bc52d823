#include "core/contact_count.hpp"

namespace jamlab {

ContactCount count_contacts(const System& sys, std::vector<int>* per_particle) {
  const Particles& p = sys.particles;
  std::vector<int> local;
  std::vector<int>& z = per_particle ? *per_particle : local;
  z.assign(p.size(), 0);
  ContactCount c;
  for (std::size_t i = 0; i < p.size(); ++i) {
    for (std::uint32_t k = sys.list.row_start[i]; k < sys.list.row_start[i + 1]; ++k) {
      const std::uint32_t j = sys.list.neighbour[k];
      const Vec3 d = sys.box.minimum_image(p.pos[i] - p.pos[j]);
      const double touch = p.radius[i] + p.radius[j];
      if (dot(d, d) < touch * touch) ++z[i], ++z[j], ++c.contacts;
    }
  }
  for (int k : z) c.carriers += k > 0;
  c.z =
      c.carriers > 0 ? 2.0 * static_cast<double>(c.contacts) / static_cast<double>(c.carriers) : 0;
  c.floater_fraction =
      p.size() ? 1.0 - static_cast<double>(c.carriers) / static_cast<double>(p.size()) : 0;
  return c;
}

}  // namespace jamlab
