#include "core/neighbour_list.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace jamlab {

namespace {
constexpr std::uint32_t kNone = 0xffffffffu;
}

void NeighbourList::remember_reference(const Particles& p, const PeriodicBox& box) {
  reference_edge_ = box.edge;
  reference_.resize(p.size());
  const double inv = 1.0 / box.edge;
  for (std::size_t i = 0; i < p.size(); ++i) reference_[i] = p.pos[i] * inv;
  max_cutoff_ = 2 * p.max_radius() + skin_;
  ++builds_;
}

void NeighbourList::sort_rows() {
  // Rows are short (about 10 entries): insertion sort beats std::sort here.
  const std::size_t n = row_start.size() - 1;
  for (std::size_t i = 0; i < n; ++i) {
    std::uint32_t* a = neighbour.data() + row_start[i];
    const std::size_t len = row_start[i + 1] - row_start[i];
    for (std::size_t k = 1; k < len; ++k) {
      const std::uint32_t v = a[k];
      std::size_t m = k;
      while (m > 0 && a[m - 1] > v) a[m] = a[m - 1], --m;
      a[m] = v;
    }
  }
}

void NeighbourList::build_brute_force(const Particles& p, const PeriodicBox& box) {
  const std::size_t n = p.size();
  row_start.assign(n + 1, 0);
  neighbour.clear();
  for (std::size_t i = 0; i < n; ++i) {
    row_start[i] = static_cast<std::uint32_t>(neighbour.size());
    for (std::size_t j = i + 1; j < n; ++j) {
      const Vec3 d = box.minimum_image(p.pos[i] - p.pos[j]);
      const double c = p.radius[i] + p.radius[j] + skin_;
      if (dot(d, d) < c * c) neighbour.push_back(static_cast<std::uint32_t>(j));
    }
  }
  row_start[n] = static_cast<std::uint32_t>(neighbour.size());
  remember_reference(p, box);
}

void NeighbourList::build(const Particles& p, const PeriodicBox& box) {
  const std::size_t n = p.size();
  const double cutoff = 2 * p.max_radius() + skin_;
  if (box.edge < 2 * cutoff) {
    throw std::runtime_error("box edge " + std::to_string(box.edge) +
                             " m is below twice the neighbour cutoff " + std::to_string(cutoff) +
                             " m: too few particles for a periodic box (minimum image breaks)");
  }
  const int cells = static_cast<int>(std::floor(box.edge / cutoff));
  if (cells < 3 || n < 64) {
    build_brute_force(p, box);
    return;
  }
  const double cell_inv = cells / box.edge;
  const std::size_t ncell = static_cast<std::size_t>(cells) * cells * cells;
  cell_head_.assign(ncell, kNone);
  cell_next_.resize(n);
  auto cell_coord = [&](double x) {
    int c = static_cast<int>(x * cell_inv);
    return c >= cells ? cells - 1 : (c < 0 ? 0 : c);
  };
  // Insert in descending order so each cell's chain runs in ascending particle index.
  for (std::size_t k = n; k-- > 0;) {
    const Vec3& x = p.pos[k];
    const std::size_t c =
        (static_cast<std::size_t>(cell_coord(x.z)) * cells + cell_coord(x.y)) * cells +
        cell_coord(x.x);
    cell_next_[k] = cell_head_[c];
    cell_head_[c] = static_cast<std::uint32_t>(k);
  }
  row_start.assign(n + 1, 0);
  neighbour.clear();
  neighbour.reserve(n * 8);
  for (std::size_t i = 0; i < n; ++i) {
    row_start[i] = static_cast<std::uint32_t>(neighbour.size());
    const Vec3& xi = p.pos[i];
    const int cx = cell_coord(xi.x), cy = cell_coord(xi.y), cz = cell_coord(xi.z);
    for (int dz = -1; dz <= 1; ++dz) {
      const int z = (cz + dz + cells) % cells;
      for (int dy = -1; dy <= 1; ++dy) {
        const int y = (cy + dy + cells) % cells;
        for (int dx = -1; dx <= 1; ++dx) {
          const int x = (cx + dx + cells) % cells;
          const std::size_t c = (static_cast<std::size_t>(z) * cells + y) * cells + x;
          for (std::uint32_t j = cell_head_[c]; j != kNone; j = cell_next_[j]) {
            if (j <= i) continue;
            const Vec3 d = box.minimum_image(xi - p.pos[j]);
            const double cut = p.radius[i] + p.radius[j] + skin_;
            if (dot(d, d) < cut * cut) neighbour.push_back(j);
          }
        }
      }
    }
  }
  row_start[n] = static_cast<std::uint32_t>(neighbour.size());
  sort_rows();
  remember_reference(p, box);
}

double NeighbourList::displacement_budget2(const Particles& p, const PeriodicBox& box) const {
  if (reference_.size() != p.size() || builds_ == 0) return -1;
  // Pair distances scale with the box; a pair outside the list had r0 >= cutoff, so now
  // r >= cutoff * L / L0 - 2 max|d|. Rebuild before that can fall below R_i + R_j.
  const double shrink = max_cutoff_ * std::max(0.0, 1.0 - box.edge / reference_edge_);
  const double budget = 0.5 * (skin_ - shrink);
  return budget > 0 ? budget * budget : -1;
}

double NeighbourList::max_displacement2(const Particles& p, const PeriodicBox& box, std::size_t lo,
                                        std::size_t hi) const {
  double worst = 0;
  for (std::size_t i = lo; i < hi; ++i) worst = std::max(worst, displacement2(i, p.pos[i], box));
  return worst;
}

bool NeighbourList::needs_rebuild(const Particles& p, const PeriodicBox& box) const {
  const double budget2 = displacement_budget2(p, box);
  return budget2 < 0 || max_displacement2(p, box, 0, p.size()) > budget2;
}

}  // namespace jamlab
