#include "measure/packing_checks.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace jamlab::measure {

namespace {

void check_size(const char* name, std::size_t size, std::size_t n, bool may_be_empty) {
  if (size == n || (may_be_empty && size == 0)) return;
  throw std::invalid_argument(std::string("packing: ") + name + " has " + std::to_string(size) +
                              " entries for " + std::to_string(n) + " particles");
}

}  // namespace

void check_packing(const Packing& packing) {
  const std::size_t n = packing.size();
  if (!(packing.box > 0) || !std::isfinite(packing.box)) {
    throw std::invalid_argument("packing: box edge must be positive and finite, got " +
                                std::to_string(packing.box));
  }
  check_size("radius", packing.radius.size(), n, false);
  check_size("velocity", packing.velocity.size(), n, true);
  check_size("mass", packing.mass.size(), n, true);
  if (!(packing.friction >= 0)) {
    throw std::invalid_argument("packing: friction must be >= 0, got " +
                                std::to_string(packing.friction));
  }
  for (std::size_t i = 0; i < n; ++i) {
    const Vec& x = packing.position[i];
    if (!std::isfinite(x[0]) || !std::isfinite(x[1]) || !std::isfinite(x[2]) ||
        !(packing.radius[i] >= 0) || !std::isfinite(packing.radius[i])) {
      throw std::invalid_argument("packing: particle " + std::to_string(i) +
                                  " has a non-finite position or a bad radius " +
                                  std::to_string(packing.radius[i]));
    }
  }
  const auto count = static_cast<std::int64_t>(n);
  for (std::size_t k = 0; k < packing.contacts.size(); ++k) {
    const Contact& c = packing.contacts[k];
    if (c.i < 0 || c.i >= count || c.j < 0 || c.j >= count || c.i == c.j) {
      throw std::invalid_argument("packing: contact " + std::to_string(k) + " joins particles " +
                                  std::to_string(c.i) + " and " + std::to_string(c.j) + " of " +
                                  std::to_string(n));
    }
  }
}

}  // namespace jamlab::measure
