// Elementary functions written as straight-line arithmetic so that the
// compiler can vectorise loops over lanes of samples (std::exp/log/sin/cos
// and friends are opaque calls and block vectorisation).
//
// Accuracy (measured in planner/test/counter_rng_test.cc against the C
// library over the ranges used here): relative error below 1e-14 for Exp,
// Tanh (for x >= 0.05), Log, and absolute error below 1e-14 for SinCos2Pi.
// Results are deterministic: the same bits in scalar and vector code
// (no FMA contraction under -std=c++17, which disables -ffp-contract=fast).
#pragma once

#include <algorithm>
#include <cstdint>

namespace sigmaplan::fast {

inline constexpr double kRoundMagic = 6755399441055744.0;  // 2^52 + 2^51

// __builtin_bit_cast rather than memcpy: it keeps the lane loops free of
// address-taken temporaries, which block if-conversion and vectorisation.
inline std::int64_t Bits(double x) { return __builtin_bit_cast(std::int64_t, x); }
inline double FromBits(std::int64_t i) { return __builtin_bit_cast(double, i); }

template <typename T>
inline T Clamp(T x, T lo, T hi) {
  return std::min(std::max(x, lo), hi);
}

/// e^x for x in [-700, 700] (clamped outside).
inline double Exp(double x) {
  constexpr double kLog2e = 1.4426950408889634;
  constexpr double kLn2Hi = 6.93147180369123816490e-01;
  constexpr double kLn2Lo = 1.90821492927058770002e-10;
  x = Clamp(x, -700.0, 700.0);
  const double t = x * kLog2e + kRoundMagic;  // round to nearest integer n
  const double n = t - kRoundMagic;
  const double r = (x - n * kLn2Hi) - n * kLn2Lo;  // |r| <= ln2/2
  // Taylor polynomial of degree 12: truncation < 0.35^13/13! ~ 2e-16.
  double p = 1.0 / 479001600.0;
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
  const std::int64_t k = Bits(t) - Bits(kRoundMagic);  // n as an integer
  return p * FromBits((k + 1023) << 52);
}

/// tanh(x) for x >= 0 (relative error < 1e-14 for x >= 0.05; absolute < 1e-16).
inline double TanhNonNegative(double x) {
  x = std::min(x, 20.0);  // tanh(20) == 1 in double precision
  return 1.0 - 2.0 / (Exp(2.0 * x) + 1.0);
}

// Single precision, for the float rollouts. Relative error (measured in
// counter_rng_test.cc, FastMath.FloatAccuracyAgainstLibm): below 2e-7 for
// Exp(float) on [-87, 88], below 1e-6 for TanhNonNegative(float) at
// x >= 0.15 (the cancellation in 1 - 2/(e^2x + 1) grows as x falls). The
// rollouts' arguments are 1/d >= 0.5 inside the potential fields and
// beta/|v| >= beta/(sqrt(2) u_max), 0.18 in case 1.
inline std::int32_t BitsF(float x) { return __builtin_bit_cast(std::int32_t, x); }
inline float FromBitsF(std::int32_t i) { return __builtin_bit_cast(float, i); }

/// e^x for x in [-87, 88] (clamped outside), single precision.
inline float Exp(float x) {
  constexpr float kRoundMagicF = 12582912.0f;  // 2^23 + 2^22
  constexpr float kLog2e = 1.44269504f;
  constexpr float kLn2Hi = 0.693359375f;  // 10 significant bits: n * kLn2Hi is exact
  constexpr float kLn2Lo = -2.12194440e-4f;
  x = Clamp(x, -87.0f, 88.0f);
  const float t = x * kLog2e + kRoundMagicF;
  const float n = t - kRoundMagicF;
  const float r = (x - n * kLn2Hi) - n * kLn2Lo;  // |r| <= ln2/2
  // Taylor polynomial of degree 7: truncation < 0.35^8/8! ~ 6e-9.
  float p = 1.0f / 5040.0f;
  p = p * r + 1.0f / 720.0f;
  p = p * r + 1.0f / 120.0f;
  p = p * r + 1.0f / 24.0f;
  p = p * r + 1.0f / 6.0f;
  p = p * r + 0.5f;
  p = p * r + 1.0f;
  p = p * r + 1.0f;
  const std::int32_t k = BitsF(t) - BitsF(kRoundMagicF);
  return p * FromBitsF((k + 127) << 23);
}

/// tanh(x) for x >= 0, single precision.
inline float TanhNonNegative(float x) {
  x = std::min(x, 10.0f);  // 1 - tanh(10) = 4e-9: rounds to 1 (half an ulp below 1: 3e-8)
  return 1.0f - 2.0f / (Exp(2.0f * x) + 1.0f);
}

/// sin(x) and cos(x), single precision, for |x| <= 1e4 (the reduction to
/// [-pi/4, pi/4] subtracts q pi/2 in three parts, exact for |q| < 2^13;
/// Cephes' minimax polynomials there). NaN in, NaN out.
inline void SinCos(float x, float* sin_out, float* cos_out) {
  constexpr float kRoundMagicF = 12582912.0f;  // 2^23 + 2^22
  constexpr float kTwoOverPi = 0.636619772f;
  constexpr float kPiOver2A = 1.5703125f;  // pi/2 = A + B + C, A and B of few bits
  constexpr float kPiOver2B = 4.837512969970703125e-4f;
  constexpr float kPiOver2C = 7.54978995489188216e-8f;
  const float t = x * kTwoOverPi + kRoundMagicF;
  const float q = t - kRoundMagicF;
  const float a = ((x - q * kPiOver2A) - q * kPiOver2B) - q * kPiOver2C;
  const float z = a * a;
  const float sin_a =
      a + a * z * (-1.6666654611e-1f + z * (8.3321608736e-3f + z * -1.9515295891e-4f));
  const float cos_a = 1.0f - 0.5f * z +
                      z * z * (4.166664568298827e-2f + z * (-1.388731625493765e-3f +
                                                             z * 2.443315711809948e-5f));
  const std::int32_t quadrant = (BitsF(t) - BitsF(kRoundMagicF)) & 3;
  *sin_out = quadrant == 0 ? sin_a : (quadrant == 1 ? cos_a : (quadrant == 2 ? -sin_a : -cos_a));
  *cos_out = quadrant == 0 ? cos_a : (quadrant == 1 ? -sin_a : (quadrant == 2 ? -cos_a : sin_a));
}

/// Natural logarithm for x in (0, 1] (normal doubles only).
inline double LogUnit(double x) {
  constexpr double kSqrtHalf = 0.70710678118654752440;
  constexpr double kLn2 = 0.69314718055994530942;
  // x = m * 2^e with m in [sqrt(1/2), sqrt(2)).
  const std::int64_t bits = Bits(x);
  std::int64_t e = ((bits >> 52) & 0x7ff) - 1023;
  double m = FromBits((bits & 0x000fffffffffffffLL) | 0x3ff0000000000000LL);
  const bool shift = m >= 2.0 * kSqrtHalf;
  m = shift ? 0.5 * m : m;
  e = shift ? e + 1 : e;
  // log m = 2 atanh(s), s = (m - 1)/(m + 1), |s| <= 0.1716: series to s^23.
  const double s = (m - 1.0) / (m + 1.0);
  const double s2 = s * s;
  double p = 1.0 / 23.0;
  p = p * s2 + 1.0 / 21.0;
  p = p * s2 + 1.0 / 19.0;
  p = p * s2 + 1.0 / 17.0;
  p = p * s2 + 1.0 / 15.0;
  p = p * s2 + 1.0 / 13.0;
  p = p * s2 + 1.0 / 11.0;
  p = p * s2 + 1.0 / 9.0;
  p = p * s2 + 1.0 / 7.0;
  p = p * s2 + 1.0 / 5.0;
  p = p * s2 + 1.0 / 3.0;
  p = p * s2 + 1.0;
  // double(e) through the round-to-integer magic number: exact for |e| < 2^51
  // and, unlike an int64 -> double conversion, vectorisable without AVX-512.
  const double e_double = FromBits(Bits(kRoundMagic) + e) - kRoundMagic;
  return 2.0 * s * p + e_double * kLn2;
}

/// sin(2 pi u) and cos(2 pi u) for u in [0, 1).
inline void SinCos2Pi(double u, double* sin_out, double* cos_out) {
  constexpr double kHalfPi = 1.57079632679489661923;
  // Quadrant q = round(4u); remainder angle a in [-pi/4, pi/4].
  const double t = 4.0 * u + kRoundMagic;
  const double q = t - kRoundMagic;
  const double a = (4.0 * u - q) * kHalfPi;
  const double a2 = a * a;
  // Taylor to a^17 (sin) and a^18 (cos): truncation < (pi/4)^19/19! ~ 1e-19.
  double ps = -1.0 / 355687428096000.0;  // -a^16/17!
  ps = ps * a2 + 1.0 / 1307674368000.0;  // a^14/15!
  ps = ps * a2 - 1.0 / 6227020800.0;     // -a^12/13!
  ps = ps * a2 + 1.0 / 39916800.0;       // a^10/11!
  ps = ps * a2 - 1.0 / 362880.0;         // -a^8/9!
  ps = ps * a2 + 1.0 / 5040.0;           // a^6/7!
  ps = ps * a2 - 1.0 / 120.0;            // -a^4/5!
  ps = ps * a2 + 1.0 / 6.0;              // a^2/3!
  const double sin_a = a - a * a2 * ps;
  double pc = 1.0 / 6402373705728000.0;   // a^18/18!
  pc = pc * a2 - 1.0 / 20922789888000.0;  // -a^16/16!
  pc = pc * a2 + 1.0 / 87178291200.0;     // a^14/14!
  pc = pc * a2 - 1.0 / 479001600.0;       // -a^12/12!
  pc = pc * a2 + 1.0 / 3628800.0;         // a^10/10!
  pc = pc * a2 - 1.0 / 40320.0;           // -a^8/8!
  pc = pc * a2 + 1.0 / 720.0;             // a^6/6!
  pc = pc * a2 - 1.0 / 24.0;              // -a^4/4!
  pc = pc * a2 + 0.5;                     // a^2/2!
  const double cos_a = 1.0 - a2 * pc;
  // Rotate by q quarter turns (q in 0..4).
  const std::int64_t quadrant = (Bits(t) - Bits(kRoundMagic)) & 3;
  const double sin_q =
      quadrant == 0 ? sin_a : (quadrant == 1 ? cos_a : (quadrant == 2 ? -sin_a : -cos_a));
  const double cos_q =
      quadrant == 0 ? cos_a : (quadrant == 1 ? -sin_a : (quadrant == 2 ? -cos_a : sin_a));
  *sin_out = sin_q;
  *cos_out = cos_q;
}

}  // namespace sigmaplan::fast
