#pragma once
// Uniform doubles from a 64-bit Mersenne Twister with a fixed conversion, so a seed gives
// the same configuration with any standard library.
#include <cmath>
#include <cstdint>
#include <random>

namespace jamlab {

class RandomStream {
 public:
  explicit RandomStream(std::uint64_t seed) : engine_(seed) {}
  double uniform() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }  // [0, 1)
  double normal() {  // Box-Muller, one value per call
    const double u1 = 1.0 - uniform(), u2 = uniform();
    return std::sqrt(-2 * std::log(u1)) * std::cos(2 * 3.14159265358979323846 * u2);
  }

 private:
  std::mt19937_64 engine_;
};

}  // namespace jamlab
