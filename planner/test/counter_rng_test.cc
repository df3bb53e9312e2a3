#include "planner/counter_rng.h"

#include <algorithm>
#include <cmath>
#include <iostream>
#include <limits>
#include <random>
#include <set>

#include <gtest/gtest.h>

#include "planner/fast_math.h"

namespace sigmaplan {
namespace {

// Known-answer vectors of Philox4x32-10 from the Random123 distribution
// (kat_vectors: counter and key all zero, all ones, and the digits of pi).
TEST(Philox, MatchesRandom123KnownAnswers) {
  EXPECT_EQ(Philox4x32({0, 0, 0, 0}, {0, 0}),
            (std::array<std::uint32_t, 4>{0x6627e8d5, 0xe169c58d, 0xbc57ac4c, 0x9b00dbd8}));
  EXPECT_EQ(Philox4x32({0xffffffff, 0xffffffff, 0xffffffff, 0xffffffff}, {0xffffffff, 0xffffffff}),
            (std::array<std::uint32_t, 4>{0x408f276d, 0x41c83b0e, 0xa20bc7c6, 0x6d5451fd}));
  EXPECT_EQ(Philox4x32({0x243f6a88, 0x85a308d3, 0x13198a2e, 0x03707344}, {0xa4093822, 0x299f31d0}),
            (std::array<std::uint32_t, 4>{0xd16cfe09, 0x94fdcceb, 0x5001e420, 0x24126ea1}));
}

TEST(CounterRng, SameKeySameDrawsAndEveryKeyFieldMatters) {
  const RngKey base{42, 7, 3, 5, RngPurpose::kControl, 0};
  EXPECT_EQ(Normals4(base), Normals4(base));
  std::set<double> firsts{Normals4(base)[0]};
  RngKey k = base;
  k.seed = 43;
  firsts.insert(Normals4(k)[0]);
  k = base;
  k.iteration = 8;
  firsts.insert(Normals4(k)[0]);
  k = base;
  k.sample = 4;
  firsts.insert(Normals4(k)[0]);
  k = base;
  k.step = 6;
  firsts.insert(Normals4(k)[0]);
  k = base;
  k.purpose = RngPurpose::kTruth;
  firsts.insert(Normals4(k)[0]);
  k = base;
  k.index = 1;
  firsts.insert(Normals4(k)[0]);
  EXPECT_EQ(firsts.size(), 7u);
}

// Box-Muller through fast_math equals the textbook formula with libm.
TEST(CounterRng, BoxMullerMatchesLibm) {
  constexpr double kTolerance = 1e-13;  // fast_math errors are < 1e-14 relative
  for (std::uint32_t i = 0; i < 1000; ++i) {
    const auto r = Philox4x32({i, 0, 0, 0}, {1, 2});
    double n[4];
    BoxMuller4(r[0], r[1], r[2], r[3], n);
    const double r0 = std::sqrt(-2.0 * std::log(UnitOpen(r[0])));
    const double a0 = 2.0 * M_PI * UnitOpen(r[1]);
    EXPECT_NEAR(n[0], r0 * std::cos(a0), kTolerance);
    EXPECT_NEAR(n[1], r0 * std::sin(a0), kTolerance);
  }
}

// Moments of 4e5 draws: mean within 4 standard errors of 0 (SE = 1/sqrt(N)),
// variance within 4 SE of 1 (SE = sqrt(2/N)), fourth moment within 4 SE of 3
// (SE = sqrt(96/N)); and the correlation of paired draws within 4/sqrt(N).
TEST(CounterRng, NormalMoments) {
  const std::uint64_t seed = 20261214;
  std::cout << "seed " << seed << "\n";
  double s1 = 0, s2 = 0, s4 = 0, s01 = 0;
  long n = 0;
  for (std::uint32_t m = 0; m < 100000; ++m) {
    const auto d = Normals4({seed, 0, m, 0, RngPurpose::kControl, 0});
    for (double x : d) {
      s1 += x;
      s2 += x * x;
      s4 += x * x * x * x;
      ++n;
    }
    s01 += d[0] * d[1];
  }
  const double mean = s1 / n, var = s2 / n - mean * mean, kurt = s4 / n;
  EXPECT_NEAR(mean, 0.0, 4.0 / std::sqrt(n));
  EXPECT_NEAR(var, 1.0, 4.0 * std::sqrt(2.0 / n));
  EXPECT_NEAR(kurt, 3.0, 4.0 * std::sqrt(96.0 / n));
  EXPECT_NEAR(s01 / 100000, 0.0, 4.0 / std::sqrt(100000.0));
}

TEST(CounterRng, FillNormalsGroupsFourPerIndex) {
  RngKey key{5, 1, 2, 3, RngPurpose::kParticleStep, 10};
  double out[6];
  FillNormals(key, 6, out);
  const auto a = Normals4(key);
  key.index = 11;
  const auto b = Normals4(key);
  EXPECT_EQ(out[3], a[3]);
  EXPECT_EQ(out[4], b[0]);
  EXPECT_EQ(out[5], b[1]);
}

// fast_math against libm over the ranges the rollouts use.
TEST(FastMath, AccuracyAgainstLibm) {
  constexpr double kRelative = 1e-14;  // stated in fast_math.h
  std::mt19937_64 rng(7);
  std::cout << "seed 7\n";
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (int i = 0; i < 200000; ++i) {
    const double x = -700.0 + 1400.0 * unit(rng);
    EXPECT_NEAR(fast::Exp(x) / std::exp(x), 1.0, kRelative);
    const double t = 0.05 + 30.0 * unit(rng);
    EXPECT_NEAR(fast::TanhNonNegative(t) / std::tanh(t), 1.0, kRelative);
    const double u = UnitOpen(static_cast<std::uint32_t>(rng()));
    EXPECT_NEAR(fast::LogUnit(u) / std::log(u), 1.0, kRelative);
    double s, c;
    fast::SinCos2Pi(u, &s, &c);
    EXPECT_NEAR(s, std::sin(2.0 * M_PI * u), kRelative);
    EXPECT_NEAR(c, std::cos(2.0 * M_PI * u), kRelative);
  }
  EXPECT_EQ(fast::TanhNonNegative(0.0), 0.0);
  EXPECT_EQ(fast::TanhNonNegative(1e9), 1.0);
  EXPECT_EQ(fast::LogUnit(1.0), 0.0);
}

// The single-precision versions (float rollouts) against libm in double.
TEST(FastMath, FloatAccuracyAgainstLibm) {
  constexpr double kExpRelative = 2e-7;   // stated in fast_math.h (measured 9.8e-8)
  constexpr double kTanhRelative = 1e-6;  // x >= 0.15 (measured 5.9e-7)
  std::mt19937_64 rng(7);
  std::cout << "seed 7\n";
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  double worst_exp = 0.0, worst_tanh = 0.0;
  for (int i = 0; i < 200000; ++i) {
    const auto x = static_cast<float>(-87.0 + 175.0 * unit(rng));
    worst_exp = std::max(worst_exp, std::abs(fast::Exp(x) / std::exp(double{x}) - 1.0));
    const auto t = static_cast<float>(0.15 + 30.0 * unit(rng));
    worst_tanh =
        std::max(worst_tanh, std::abs(fast::TanhNonNegative(t) / std::tanh(double{t}) - 1.0));
  }
  std::cout << "worst relative error: Exp " << worst_exp << ", TanhNonNegative " << worst_tanh
            << "\n";
  EXPECT_LE(worst_exp, kExpRelative);
  EXPECT_LE(worst_tanh, kTanhRelative);
  EXPECT_EQ(fast::TanhNonNegative(0.0f), 0.0f);
  EXPECT_EQ(fast::TanhNonNegative(1e9f), 1.0f);
}

TEST(FastMath, FloatSinCosAgainstLibm) {
  // fast_math.h states |x| <= 1e4; the unicycle rollouts' headings stay
  // within a few turns of the robot's.
  constexpr double kNearAbsolute = 2e-7;  // |x| <= 10
  constexpr double kFarAbsolute = 1e-6;   // |x| <= 1e4
  std::mt19937_64 rng(11);
  std::cout << "seed 11\n";
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  double worst_near = 0.0, worst_far = 0.0;
  for (int i = 0; i < 200000; ++i) {
    for (const double scale : {10.0, 1e4}) {
      const auto x = static_cast<float>(scale * unit(rng));
      float s, c;
      fast::SinCos(x, &s, &c);
      const double error =
          std::max(std::abs(s - std::sin(double{x})), std::abs(c - std::cos(double{x})));
      double& worst = scale == 10.0 ? worst_near : worst_far;
      worst = std::max(worst, error);
    }
  }
  std::cout << "worst absolute error: SinCos(float) " << worst_near << " (|x| <= 10), "
            << worst_far << " (|x| <= 1e4)\n";
  EXPECT_LE(worst_near, kNearAbsolute);
  EXPECT_LE(worst_far, kFarAbsolute);
  float s, c;
  fast::SinCos(0.0f, &s, &c);
  EXPECT_EQ(s, 0.0f);
  EXPECT_EQ(c, 1.0f);
  fast::SinCos(std::numeric_limits<float>::quiet_NaN(), &s, &c);
  EXPECT_TRUE(std::isnan(s) && std::isnan(c));
}

}  // namespace
}  // namespace sigmaplan
