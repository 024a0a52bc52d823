#pragma once
// x^a for the force laws' fractional exponents, written so that the compiler can put it in a
// SIMD lane: std::pow has no vector variant unless -ffast-math, and one call per contact
// kept the emulsion kernel scalar (and its slowest). exp(a log x), both evaluated by series
// on reduced arguments to about 1e-16 relative.
#include <bit>
#include <cmath>
#include <cstdint>

namespace jamlab {

// x^a for normal x > 0 and |a log x| < 700; relative error below 1e-15 (tested against
// std::pow). Other x give an unspecified finite or NaN value, which callers mask.
inline double pow_positive(double x, double a) {
  constexpr double kLn2Hi = 6.93147180369123816490e-01;  // ln 2 in 32 bits (k ln2_hi is exact)
  constexpr double kLn2Lo = 1.90821492927058770002e-10;  // the rest of ln 2
  constexpr double kLn2 = 0.693147180559945309417;
  constexpr double kSqrt2 = 1.41421356237309504880;
  // x = 2^e m with m in [1/sqrt 2, sqrt 2).
  const std::uint64_t bits = std::bit_cast<std::uint64_t>(x);
  int e = static_cast<int>(static_cast<std::uint32_t>(bits >> 52)) - 1023;
  double m = std::bit_cast<double>((bits & 0x000fffffffffffffULL) | 0x3ff0000000000000ULL);
  const bool high = m > kSqrt2;
  m = high ? 0.5 * m : m;
  e = high ? e + 1 : e;
  // log m = 2 atanh(s), s = (m - 1)/(m + 1), |s| < 0.172: the odd series to s^23 leaves
  // under 1e-18.
  const double s = (m - 1) / (m + 1), s2 = s * s;
  double series = 1.0 / 23;
  series = series * s2 + 1.0 / 21;
  series = series * s2 + 1.0 / 19;
  series = series * s2 + 1.0 / 17;
  series = series * s2 + 1.0 / 15;
  series = series * s2 + 1.0 / 13;
  series = series * s2 + 1.0 / 11;
  series = series * s2 + 1.0 / 9;
  series = series * s2 + 1.0 / 7;
  series = series * s2 + 1.0 / 5;
  series = series * s2 + 1.0 / 3;
  series = series * s2 + 1.0;
  const double log_m = 2 * s * series;
  const double de = static_cast<double>(e);
  // y = a log x, and exp y = 2^k exp r with |r| <= ln2 / 2.
  const double y_hi = a * (de * kLn2Hi), y_lo = a * (de * kLn2Lo + log_m);
  const double y = y_hi + y_lo;
  const double kd = std::nearbyint(y * (1 / kLn2));
  const double r = (y_hi - kd * kLn2Hi) + (y_lo - kd * kLn2Lo);
  // exp r by Taylor to r^14 (remainder below 1e-18 for |r| < 0.35).
  double p = 1.0 / 87178291200.0;  // 1/14!
  p = p * r + 1.0 / 6227020800.0;
  p = p * r + 1.0 / 479001600.0;
  p = p * r + 1.0 / 39916800.0;
  p = p * r + 1.0 / 3628800.0;
  p = p * r + 1.0 / 362880.0;
  p = p * r + 1.0 / 40320.0;
  p = p * r + 1.0 / 5040.0;
  p = p * r + 1.0 / 720.0;
  p = p * r + 1.0 / 120.0;
  p = p * r + 1.0 / 24.0;
  p = p * r + 1.0 / 6.0;
  p = p * r + 0.5;
  p = p * r + 1.0;
  p = p * r + 1.0;
  const int k = static_cast<int>(kd);
  const double two_k = std::bit_cast<double>(static_cast<std::uint64_t>(k + 1023) << 52);
  return p * two_k;
}

}  // namespace jamlab
