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
  constexpr double kLn2 = 0.693147180559945309417;
  constexpr double kInvLn2 = 1.44269504088896340736;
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
  constexpr double kOdd[] = {1.0 / 21, 1.0 / 19, 1.0 / 17, 1.0 / 15, 1.0 / 13, 1.0 / 11,
                             1.0 / 9,  1.0 / 7,  1.0 / 5,  1.0 / 3,  1.0};
  double series = 1.0 / 23;
  for (double c : kOdd) series = series * s2 + c;
  const double a_log_m = a * (2 * s * series);
  // x^a = 2^(a e) m^a. a e is split exactly as hi + lo: a_hi keeps 41 bits of a, so that
  // a_hi e (|e| < 2^11) is exact; the rest is tiny. Rounding a e instead costs up to
  // |a e| 1e-16 in the exponent, 2e-14 at x = 1e-300, unless fused multiply-adds happen
  // to recover it: this form is exact with or without them.
  const double a_hi = std::bit_cast<double>(std::bit_cast<std::uint64_t>(a) & ~0xfffULL);
  const double de = static_cast<double>(e);
  const double hi = a_hi * de, lo = (a - a_hi) * de;
  // x^a = 2^k exp r, k the nearest integer to a log2 x, r = (a e - k) ln 2 + a log m.
  const double kd = std::nearbyint(hi + (lo + a_log_m * kInvLn2));
  const double r = ((hi - kd) + lo) * kLn2 + a_log_m;  // hi - kd is exact (|hi - kd| < 1)
  // exp r by Taylor to r^14 (remainder below 1e-18 for |r| < 0.35).
  constexpr double kInverseFactorial[] = {1.0 / 6227020800.0,
                                          1.0 / 479001600.0,
                                          1.0 / 39916800.0,
                                          1.0 / 3628800.0,
                                          1.0 / 362880.0,
                                          1.0 / 40320.0,
                                          1.0 / 5040.0,
                                          1.0 / 720.0,
                                          1.0 / 120.0,
                                          1.0 / 24.0,
                                          1.0 / 6.0,
                                          0.5,
                                          1.0,
                                          1.0};  // 1/13! down to 1/0!
  double p = 1.0 / 87178291200.0;                // 1/14!
  for (double c : kInverseFactorial) p = p * r + c;
  const int k = static_cast<int>(kd);
  const double two_k = std::bit_cast<double>(static_cast<std::uint64_t>(k + 1023) << 52);
  return p * two_k;
}

}  // namespace jamlab
