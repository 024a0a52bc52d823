#include "lattices.hpp"

#include <cmath>

namespace jamlab::measure::testing {

Packing lattice_packing(std::vector<Vec> positions, double box, double contact_distance,
                        double overlap, double force) {
  Packing p;
  p.box = box;
  p.position = std::move(positions);
  const std::size_t n = p.position.size();
  p.radius.assign(n, contact_distance / 2 + overlap);
  const double reach = contact_distance * (1 + 1e-9);
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = i + 1; j < n; ++j) {
      Vec b;
      double r2 = 0;
      for (int a = 0; a < 3; ++a) {
        double d = p.position[i][a] - p.position[j][a];
        d -= box * std::nearbyint(d / box);
        b[a] = d;
        r2 += d * d;
      }
      if (r2 > reach * reach) continue;
      const double r = std::sqrt(r2);
      Contact c;
      c.i = static_cast<std::int64_t>(i);
      c.j = static_cast<std::int64_t>(j);
      c.branch = b;
      c.overlap = overlap;
      for (int a = 0; a < 3; ++a) c.fn[a] = force * b[a] / r;
      p.contacts.push_back(c);
    }
  }
  return p;
}

Packing simple_cubic(int cells, double a, double overlap, double force) {
  std::vector<Vec> x;
  for (int i = 0; i < cells; ++i) {
    for (int j = 0; j < cells; ++j) {
      for (int k = 0; k < cells; ++k) x.push_back({(i + 0.5) * a, (j + 0.5) * a, (k + 0.5) * a});
    }
  }
  return lattice_packing(std::move(x), cells * a, a, overlap, force);
}

Packing fcc(int cells, double a, double overlap, double force) {
  const double basis[4][3] = {{0, 0, 0}, {0.5, 0.5, 0}, {0.5, 0, 0.5}, {0, 0.5, 0.5}};
  std::vector<Vec> x;
  for (int i = 0; i < cells; ++i) {
    for (int j = 0; j < cells; ++j) {
      for (int k = 0; k < cells; ++k) {
        for (const auto& b : basis) {
          x.push_back({(i + b[0] + 0.25) * a, (j + b[1] + 0.25) * a, (k + b[2] + 0.25) * a});
        }
      }
    }
  }
  return lattice_packing(std::move(x), cells * a, a / std::sqrt(2.0), overlap, force);
}

Packing graph_packing(int n, const std::vector<std::pair<int, int>>& edges, double friction) {
  Packing p;
  p.box = 10.0 * n;
  p.friction = friction;
  for (int i = 0; i < n; ++i) {
    p.position.push_back({10.0 * i + 1, 1, 1});
    p.radius.push_back(1);
  }
  for (const auto& [i, j] : edges) {
    Contact c;
    c.i = i;
    c.j = j;
    c.branch = {1.9, 0, 0};
    c.overlap = 0.05;
    c.fn = {1, 0, 0};
    p.contacts.push_back(c);
  }
  return p;
}

}  // namespace jamlab::measure::testing
