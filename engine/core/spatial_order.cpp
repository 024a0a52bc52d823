#include "core/spatial_order.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace jamlab {

namespace {
// Spreads the low 21 bits of v so that two zero bits separate each.
std::uint64_t spread3(std::uint64_t v) {
  v &= 0x1fffff;
  v = (v | v << 32) & 0x1f00000000ffffull;
  v = (v | v << 16) & 0x1f0000ff0000ffull;
  v = (v | v << 8) & 0x100f00f00f00f00full;
  v = (v | v << 4) & 0x10c30c30c30c30c3ull;
  v = (v | v << 2) & 0x1249249249249249ull;
  return v;
}
}  // namespace

std::vector<std::uint32_t> morton_order(const std::vector<Vec3>& positions, const PeriodicBox& box,
                                        double cell) {
  const int cells = std::clamp(static_cast<int>(box.edge / cell), 1, 1 << 21);
  const double scale = cells / box.edge;
  std::vector<std::uint64_t> key(positions.size());
  auto c = [&](double x) {
    return static_cast<std::uint64_t>(std::clamp(static_cast<int>(x * scale), 0, cells - 1));
  };
  for (std::size_t i = 0; i < positions.size(); ++i) {
    const Vec3& x = positions[i];
    key[i] = spread3(c(x.x)) | spread3(c(x.y)) << 1 | spread3(c(x.z)) << 2;
  }
  std::vector<std::uint32_t> order(positions.size());
  std::iota(order.begin(), order.end(), 0u);
  std::stable_sort(order.begin(), order.end(),
                   [&](std::uint32_t a, std::uint32_t b) { return key[a] < key[b]; });
  return order;
}

}  // namespace jamlab
