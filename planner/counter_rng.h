// Counter-based random numbers (Philox4x32-10, Salmon et al., SC'11): the
// draw for a key is a pure function of (seed, iteration, sample, step,
// stream), so any process regenerates the same samples from the same inputs.
#pragma once

#include <array>
#include <cmath>
#include <cstdint>

namespace sigmaplan {

/// What a draw is for; keeps streams of different purposes apart.
enum class RngPurpose : std::uint32_t {
  kControl = 0,        ///< MPPI control perturbation
  kParticleInit = 1,   ///< Monte Carlo particles drawn from the belief
  kParticleStep = 2,   ///< Monte Carlo particle process noise
  kTruth = 3,          ///< ground-truth agent noise in the simulator
  kDetection = 4,      ///< simulated detection noise
};

struct RngKey {
  std::uint64_t seed{0};
  std::uint32_t iteration{0};
  std::uint32_t sample{0};
  std::uint32_t step{0};
  RngPurpose purpose{RngPurpose::kControl};
  std::uint32_t index{0};  ///< within the purpose (< 2^28), e.g. agent * K + particle
};

/// Philox4x32-10 block: four independent uniform 32-bit words.
inline std::array<std::uint32_t, 4> Philox4x32(std::array<std::uint32_t, 4> ctr,
                                               std::array<std::uint32_t, 2> key) {
  constexpr std::uint32_t kM0 = 0xD2511F53u, kM1 = 0xCD9E8D57u;
  constexpr std::uint32_t kW0 = 0x9E3779B9u, kW1 = 0xBB67AE85u;
  for (int round = 0; round < 10; ++round) {
    const std::uint64_t p0 = static_cast<std::uint64_t>(kM0) * ctr[0];
    const std::uint64_t p1 = static_cast<std::uint64_t>(kM1) * ctr[2];
    ctr = {static_cast<std::uint32_t>(p1 >> 32) ^ ctr[1] ^ key[0], static_cast<std::uint32_t>(p1),
           static_cast<std::uint32_t>(p0 >> 32) ^ ctr[3] ^ key[1], static_cast<std::uint32_t>(p0)};
    key[0] += kW0;
    key[1] += kW1;
  }
  return ctr;
}

/// Uniform in (0, 1), never 0 or 1.
inline double UnitOpen(std::uint32_t x) { return (static_cast<double>(x) + 0.5) * 0x1p-32; }

/// Four independent standard normal draws for a key (Box-Muller).
inline std::array<double, 4> Normals4(const RngKey& k) {
  const std::uint32_t c3 = (static_cast<std::uint32_t>(k.purpose) << 28) | (k.index & 0x0FFFFFFFu);
  const auto r = Philox4x32({k.iteration, k.sample, k.step, c3},
                            {static_cast<std::uint32_t>(k.seed),
                             static_cast<std::uint32_t>(k.seed >> 32)});
  constexpr double kTwoPi = 6.283185307179586;
  const double r0 = std::sqrt(-2.0 * std::log(UnitOpen(r[0])));
  const double r1 = std::sqrt(-2.0 * std::log(UnitOpen(r[2])));
  const double a0 = kTwoPi * UnitOpen(r[1]);
  const double a1 = kTwoPi * UnitOpen(r[3]);
  return {r0 * std::cos(a0), r0 * std::sin(a0), r1 * std::cos(a1), r1 * std::sin(a1)};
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
