#include "core/initial_config.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "contract/worker_errors.hpp"
#include "core/random_stream.hpp"
#include "core/spatial_order.hpp"
#include "measure/packing_io.hpp"

namespace jamlab {

std::vector<double> draw_radii(const SceneSpec& s) {
  if (s.polydispersity == "list") return s.radii;
  std::vector<double> r(static_cast<std::size_t>(s.n), s.radius);
  if (s.polydispersity == "lognormal") {
    // ln R normal with width w, mean chosen so that <R> = radius.
    RandomStream rng(s.seed ^ 0x9e3779b97f4a7c15ull);
    const double w = s.polydispersity_width, mu = std::log(s.radius) - 0.5 * w * w;
    for (double& x : r) x = std::exp(mu + w * std::clamp(rng.normal(), -3.0, 3.0));
  }
  return r;
}

void random_start(const SceneSpec& s, double phi, System& sys) {
  Particles& p = sys.particles;
  std::vector<double> radii = draw_radii(s);
  // Largest first: insertion then rarely fails at phi ~ 0.2-0.3.
  std::sort(radii.begin(), radii.end(), std::greater<>());
  const std::size_t n = radii.size();
  p.resize(n, s.frictional());
  p.radius = radii;
  p.set_masses(s.density);
  const double edge = std::cbrt(p.solid_volume() / phi);
  sys.box.edge = edge;
  RandomStream rng(s.seed);
  // Cell grid with cells no smaller than the largest diameter.
  const double rmax = radii.front();
  const int cells = std::max(1, static_cast<int>(edge / (2 * rmax)));
  const double inv_cell = cells / edge;
  std::vector<std::vector<std::uint32_t>> grid(static_cast<std::size_t>(cells) * cells * cells);
  auto coord = [&](double x) { return std::min(cells - 1, static_cast<int>(x * inv_cell)); };
  const long long max_tries = 100000;
  for (std::size_t i = 0; i < n; ++i) {
    bool placed = false;
    for (long long attempt = 0; attempt < max_tries && !placed; ++attempt) {
      const Vec3 x{rng.uniform() * edge, rng.uniform() * edge, rng.uniform() * edge};
      const int cx = coord(x.x), cy = coord(x.y), cz = coord(x.z);
      bool clear = true;
      const int reach = cells >= 3 ? 1 : 0;
      for (int dz = -reach; dz <= reach && clear; ++dz)
        for (int dy = -reach; dy <= reach && clear; ++dy)
          for (int dx = -reach; dx <= reach && clear; ++dx) {
            const std::size_t c = ((static_cast<std::size_t>((cz + dz + cells) % cells) * cells) +
                                   (cy + dy + cells) % cells) *
                                      cells +
                                  (cx + dx + cells) % cells;
            for (std::uint32_t j : grid[c]) {
              const Vec3 d = sys.box.minimum_image(x - p.pos[j]);
              const double touch = radii[i] + radii[j];
              if (dot(d, d) < touch * touch) {
                clear = false;
                break;
              }
            }
          }
      if (cells < 3 && clear) {  // tiny boxes: check everyone
        for (std::size_t j = 0; j < i && clear; ++j) {
          const Vec3 d = sys.box.minimum_image(x - p.pos[j]);
          if (dot(d, d) < (radii[i] + radii[j]) * (radii[i] + radii[j])) clear = false;
        }
      }
      if (clear) {
        p.pos[i] = x;
        grid[(static_cast<std::size_t>(cz) * cells + cy) * cells + cx].push_back(
            static_cast<std::uint32_t>(i));
        placed = true;
      }
    }
    if (!placed)
      throw InputError("protocol.phi_start", "could not place particle " + std::to_string(i) +
                                                 " without overlap at phi " + std::to_string(phi) +
                                                 "; use a lower phi_start");
  }
  // Insertion order is random in space; store particles along a Morton curve instead so that
  // the force loop finds a particle's neighbours near it in memory. Particles move little
  // from here on (affine compression, then relaxation), so one ordering serves the run.
  const std::vector<std::uint32_t> order = morton_order(p.pos, sys.box, 2 * rmax);
  std::vector<Vec3> pos(n);
  std::vector<double> rad(n);
  for (std::size_t k = 0; k < n; ++k) pos[k] = p.pos[order[k]], rad[k] = radii[order[k]];
  p.pos.swap(pos);
  p.radius.swap(rad);
  p.set_masses(s.density);
  sys.anchor_edge = edge;
  sys.anchor_step = 0;
}

void extxyz_start(const SceneSpec& s, const std::string& path, System& sys) {
  measure::ExtxyzFile file;
  try {
    file = measure::read_extxyz(path);
  } catch (const measure::FileFormatError& e) {
    throw InputError("protocol.start.path", e.what());  // "file:line: problem"
  } catch (const std::runtime_error& e) {
    throw InputError("protocol.start.path", e.what());  // cannot open
  }
  const measure::Packing& pk = file.packing;
  const measure::ExtxyzExtras& extras = file.extras;
  if (static_cast<long long>(pk.size()) != s.n)
    throw InputError("scene.n", std::to_string(s.n) + " but \"" + path + "\" holds " +
                                    std::to_string(pk.size()) + " particles");
  Particles& p = sys.particles;
  p.resize(pk.size(), s.frictional());
  for (std::size_t i = 0; i < pk.size(); ++i) {
    p.pos[i] = {pk.position[i][0], pk.position[i][1], pk.position[i][2]};
    if (!pk.velocity.empty()) p.vel[i] = {pk.velocity[i][0], pk.velocity[i][1], pk.velocity[i][2]};
    if (p.rotational() && !extras.omega.empty())
      p.omega[i] = {extras.omega[i][0], extras.omega[i][1], extras.omega[i][2]};
    if (!(pk.radius[i] > 0))
      throw InputError("protocol.start.path", "particle " + std::to_string(i) + " has radius " +
                                                  std::to_string(pk.radius[i]));
    p.radius[i] = pk.radius[i];
  }
  p.set_masses(s.density);
  sys.box.edge = pk.box;
  for (Vec3& x : p.pos) x = sys.box.wrap(x);
  sys.step = extras.step;
  sys.time = extras.time;
  sys.anchor_edge = pk.box;
  sys.anchor_step = sys.step;
}

}  // namespace jamlab
