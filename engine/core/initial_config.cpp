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

namespace {

// Whether particle i at x keeps clear of all particles placed before it (0..i-1).
bool clear_of_all(const Vec3& x, std::size_t i, const std::vector<double>& radii,
                  const std::vector<Vec3>& pos, const PeriodicBox& box) {
  for (std::size_t j = 0; j < i; ++j) {
    const Vec3 d = box.minimum_image(x - pos[j]);
    if (dot(d, d) < (radii[i] + radii[j]) * (radii[i] + radii[j])) return false;
  }
  return true;
}

// The particles placed so far, binned in a cubic cell grid with cells no smaller than the
// largest diameter: a trial position can only touch particles in its own or the 26
// neighbouring cells, so each test costs a few distances instead of one per placed particle.
class InsertionGrid {
 public:
  InsertionGrid(double edge, double rmax)
      : cells_(std::max(1, static_cast<int>(edge / (2 * rmax)))),
        inv_cell_(cells_ / edge),
        bins_(static_cast<std::size_t>(cells_) * cells_ * cells_) {}

  // Whether particle i at x keeps clear of every particle placed before it. Fewer than 3
  // cells a side, the neighbouring cells would be the same cells seen again, so every placed
  // particle is tested instead.
  bool clear(const Vec3& x, std::size_t i, const std::vector<double>& radii,
             const std::vector<Vec3>& pos, const PeriodicBox& box) const {
    if (cells_ < 3) return clear_of_all(x, i, radii, pos, box);
    const int cx = coord(x.x), cy = coord(x.y), cz = coord(x.z);
    for (int dz = -1; dz <= 1; ++dz)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          for (std::uint32_t j : bins_[bin(cx + dx, cy + dy, cz + dz)]) {
            const Vec3 d = box.minimum_image(x - pos[j]);
            const double touch = radii[i] + radii[j];
            if (dot(d, d) < touch * touch) return false;
          }
        }
    return true;
  }

  void insert(const Vec3& x, std::size_t i) {
    bins_[bin(coord(x.x), coord(x.y), coord(x.z))].push_back(static_cast<std::uint32_t>(i));
  }

 private:
  int coord(double x) const { return std::min(cells_ - 1, static_cast<int>(x * inv_cell_)); }

  // The bin of cell (cx, cy, cz), each coordinate taken periodically (one box away at most).
  std::size_t bin(int cx, int cy, int cz) const {
    return ((static_cast<std::size_t>((cz + cells_) % cells_) * cells_) + (cy + cells_) % cells_) *
               cells_ +
           (cx + cells_) % cells_;
  }

  int cells_;
  double inv_cell_;
  std::vector<std::vector<std::uint32_t>> bins_;
};

// Draws uniform positions for particle i until one overlaps no particle placed before it;
// false when none of max_tries does.
bool place_particle(std::size_t i, const std::vector<double>& radii, RandomStream& rng,
                    InsertionGrid& grid, System& sys) {
  Particles& p = sys.particles;
  const double edge = sys.box.edge;
  const long long max_tries = 100000;
  for (long long attempt = 0; attempt < max_tries; ++attempt) {
    const Vec3 x{rng.uniform() * edge, rng.uniform() * edge, rng.uniform() * edge};
    if (grid.clear(x, i, radii, p.pos, sys.box)) {
      p.pos[i] = x;
      grid.insert(x, i);
      return true;
    }
  }
  return false;
}

// Insertion order is random in space; store particles along a Morton curve instead so that
// the force loop finds a particle's neighbours near it in memory. Particles move little
// from here on (affine compression, then relaxation), so one ordering serves the run.
void store_in_morton_order(const std::vector<double>& radii, System& sys) {
  Particles& p = sys.particles;
  const std::size_t n = radii.size();
  const double rmax = radii.front();
  const std::vector<std::uint32_t> order = morton_order(p.pos, sys.box, 2 * rmax);
  std::vector<Vec3> pos(n);
  std::vector<double> rad(n);
  for (std::size_t k = 0; k < n; ++k) pos[k] = p.pos[order[k]], rad[k] = radii[order[k]];
  p.pos.swap(pos);
  p.radius.swap(rad);
}

}  // namespace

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
  InsertionGrid grid(edge, radii.front());
  for (std::size_t i = 0; i < n; ++i) {
    if (!place_particle(i, radii, rng, grid, sys))
      throw InputError("protocol.phi_start", "could not place particle " + std::to_string(i) +
                                                 " without overlap at phi " + std::to_string(phi) +
                                                 "; use a lower phi_start");
  }
  store_in_morton_order(radii, sys);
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
