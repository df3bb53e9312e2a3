// Counter-based random numbers (Philox4x32-10, Salmon et al., SC'11): the
// draw for a key is a pure function of (seed, iteration, sample, step,
// stream), so any process regenerates the same samples from the same inputs.
#pragma once

#include <array>
#include <cmath>
#include <cstdint>

#include "planner/fast_math.h"

namespace sigmaplan {

/// What a draw is for; keeps streams of different purposes apart.
enum class RngPurpose : std::uint32_t {
  kControl = 0,       ///< MPPI control perturbation
  kParticleInit = 1,  ///< Monte Carlo particles drawn from the belief
  kParticleStep = 2,  ///< Monte Carlo particle process noise
  kTruth = 3,         ///< ground-truth agent noise in the simulator
  kSensor = 4,        ///< detection noise of the simulated people sensor
};

struct RngKey {
  std::uint64_t seed{0};
  std::uint32_t iteration{0};
  std::uint32_t sample{0};
  std::uint32_t step{0};
  RngPurpose purpose{RngPurpose::kControl};
  std::uint32_t index{0};  ///< within the purpose (< 2^28), e.g. agent * K + particle
};

/// Philox4x32 round multipliers and Weyl key increments.
inline constexpr std::uint32_t kPhiloxM0 = 0xD2511F53u, kPhiloxM1 = 0xCD9E8D57u;
inline constexpr std::uint32_t kPhiloxW0 = 0x9E3779B9u, kPhiloxW1 = 0xBB67AE85u;

/// Philox4x32-10 block: four independent uniform 32-bit words.
inline std::array<std::uint32_t, 4> Philox4x32(std::array<std::uint32_t, 4> ctr,
                                               std::array<std::uint32_t, 2> key) {
  for (int round = 0; round < 10; ++round) {
    const std::uint64_t p0 = static_cast<std::uint64_t>(kPhiloxM0) * ctr[0];
    const std::uint64_t p1 = static_cast<std::uint64_t>(kPhiloxM1) * ctr[2];
    ctr = {static_cast<std::uint32_t>(p1 >> 32) ^ ctr[1] ^ key[0], static_cast<std::uint32_t>(p1),
           static_cast<std::uint32_t>(p0 >> 32) ^ ctr[3] ^ key[1], static_cast<std::uint32_t>(p0)};
    key[0] += kPhiloxW0;
    key[1] += kPhiloxW1;
  }
  return ctr;
}

/// Uniform in (0, 1), never 0 or 1.
inline double UnitOpen(std::uint32_t x) { return (static_cast<double>(x) + 0.5) * 0x1p-32; }

inline std::uint32_t CounterWord3(RngPurpose purpose, std::uint32_t index) {
  return (static_cast<std::uint32_t>(purpose) << 28) | (index & 0x0FFFFFFFu);
}

inline std::array<std::uint32_t, 2> KeyWords(std::uint64_t seed) {
  return {static_cast<std::uint32_t>(seed), static_cast<std::uint32_t>(seed >> 32)};
}

/// Box-Muller on four uniform words: two radii from words 0 and 2, two angles
/// from words 1 and 3. The elementary functions are the vectorisable ones of
/// fast_math.h, so batch code that repeats these operations per lane gets the
/// same bits.
inline void BoxMuller4(std::uint32_t w0, std::uint32_t w1, std::uint32_t w2, std::uint32_t w3,
                       double* out) {
  const double r0 = std::sqrt(-2.0 * fast::LogUnit(UnitOpen(w0)));
  const double r1 = std::sqrt(-2.0 * fast::LogUnit(UnitOpen(w2)));
  double s0, c0, s1, c1;
  fast::SinCos2Pi(UnitOpen(w1), &s0, &c0);
  fast::SinCos2Pi(UnitOpen(w3), &s1, &c1);
  out[0] = r0 * c0;
  out[1] = r0 * s0;
  out[2] = r1 * c1;
  out[3] = r1 * s1;
}

/// Four independent standard normal draws for a key.
inline std::array<double, 4> Normals4(const RngKey& k) {
  const auto r = Philox4x32({k.iteration, k.sample, k.step, CounterWord3(k.purpose, k.index)},
                            KeyWords(k.seed));
  std::array<double, 4> out;
  BoxMuller4(r[0], r[1], r[2], r[3], out.data());
  return out;
}

/// Philox4x32-10 of the keys of N consecutive samples, key.sample + l for
/// lane l: words[w][l] is word w of lane l. The same words as Philox4x32,
/// laid out so that the compiler vectorises over lanes.
template <int N>
inline void PhiloxLanes(const RngKey& key, std::uint32_t words[4][N]) {
  std::uint32_t* c0 = words[0];
  std::uint32_t* c1 = words[1];
  std::uint32_t* c2 = words[2];
  std::uint32_t* c3 = words[3];
  for (int l = 0; l < N; ++l) {
    c0[l] = key.iteration;
    c1[l] = key.sample + static_cast<std::uint32_t>(l);
    c2[l] = key.step;
    c3[l] = CounterWord3(key.purpose, key.index);
  }
  std::array<std::uint32_t, 2> k = KeyWords(key.seed);
  for (int round = 0; round < 10; ++round) {
    // Not unrolled, so that the loop vectoriser (not SLP) takes the lanes.
#pragma GCC unroll 1
    for (int l = 0; l < N; ++l) {
      const std::uint32_t a = c0[l], b = c2[l];
      const std::uint32_t hi0 = static_cast<std::uint32_t>((std::uint64_t{kPhiloxM0} * a) >> 32);
      const std::uint32_t hi1 = static_cast<std::uint32_t>((std::uint64_t{kPhiloxM1} * b) >> 32);
      const std::uint32_t n0 = hi1 ^ c1[l] ^ k[0];
      const std::uint32_t n2 = hi0 ^ c3[l] ^ k[1];
      c1[l] = kPhiloxM1 * b;
      c3[l] = kPhiloxM0 * a;
      c0[l] = n0;
      c2[l] = n2;
    }
    k[0] += kPhiloxW0;
    k[1] += kPhiloxW1;
  }
}

/// Draws 0 and 1 of Normals4 for the N samples key.sample + l (same bits),
/// without computing draws 2 and 3.
template <int N>
inline void NormalPairLanes(const RngKey& key, double* __restrict n0, double* __restrict n1) {
  std::uint32_t words[4][N];
  PhiloxLanes<N>(key, words);
  for (int l = 0; l < N; ++l) {
    const double r = std::sqrt(-2.0 * fast::LogUnit(UnitOpen(words[0][l])));
    double s, c;
    fast::SinCos2Pi(UnitOpen(words[1][l]), &s, &c);
    n0[l] = r * c;
    n1[l] = r * s;
  }
}

/// `count` standard normals, four per index: out[i] is draw i % 4 of index
/// key.index + i / 4.
inline void FillNormals(RngKey key, int count, double* out) {
  for (int i = 0; i < count; i += 4, ++key.index) {
    const auto n = Normals4(key);
    for (int j = 0; j < 4 && i + j < count; ++j) out[i + j] = n[j];
  }
}

}  // namespace sigmaplan
