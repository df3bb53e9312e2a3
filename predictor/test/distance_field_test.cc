#include "predictor/distance_field.h"

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <limits>
#include <random>

#include "predictor/test/test_maps.h"

namespace sigmaplan {
namespace {

// The transform is exact: against the brute-force minimum over every
// obstacle cell, on random grids (seed printed), to rounding.
TEST(DistanceField, ExactAgainstBruteForce) {
  constexpr std::uint32_t kSeed = 20261216;
  std::cout << "seed " << kSeed << "\n";
  std::mt19937 rng(kSeed);
  for (int trial = 0; trial < 20; ++trial) {
    OccupancyGrid g;
    g.resolution = 0.1;
    g.origin = {-1.0, 2.0};
    g.width = 3 + static_cast<int>(rng() % 30);
    g.height = 3 + static_cast<int>(rng() % 30);
    g.cells.resize(static_cast<std::size_t>(g.width) * g.height);
    const double density = 0.02 + 0.2 * (rng() % 100) / 100.0;
    for (auto& c : g.cells) c = std::uniform_real_distribution<>(0, 1)(rng) < density ? 100 : 0;
    g.cells[rng() % g.cells.size()] = 100;  // at least one
    const DistanceField field(g);
    for (int j = 0; j < g.height; ++j) {
      for (int i = 0; i < g.width; ++i) {
        double best = std::numeric_limits<double>::infinity();
        for (int q = 0; q < g.height; ++q) {
          for (int p = 0; p < g.width; ++p) {
            if (g.cells[q * g.width + p] >= 50) best = std::min(best, std::hypot(p - i, q - j));
          }
        }
        const Eigen::Vector2d centre = g.origin + g.resolution * Eigen::Vector2d(i + 0.5, j + 0.5);
        ASSERT_NEAR(field.Distance(centre), best * g.resolution - 0.5 * g.resolution, 1e-12)
            << "trial " << trial << " cell " << i << ", " << j;
      }
    }
  }
}

// A wall along x = 0: the distance grows linearly away from it, is 0 on its
// boundary, negative inside; unknown cells count as obstacles unless told.
TEST(DistanceField, WallBoundaryAndUnknownCells) {
  OccupancyGrid g = testing::FreeGrid(0.05, {-1.0, -1.0}, 40, 40);
  for (int j = 0; j < 40; ++j) g.cells[j * 40 + 20] = 100;  // cells covering x in [0, 0.05)
  const DistanceField field(g);
  EXPECT_NEAR(field.Distance({0.55, 0.3}), 0.5, 1e-12);  // the wall ends at x = 0.05
  EXPECT_NEAR(field.Distance({-0.4, 0.3}), 0.4, 1e-12);  // and begins at x = 0
  EXPECT_NEAR(field.Distance({0.05, 0.0}), 0.0, 1e-12);  // between wall and free centres
  EXPECT_LT(field.Distance({0.025, 0.0}), 0.0);
  EXPECT_TRUE(field.Occupied({0.01, 0.5}));
  EXPECT_FALSE(field.Occupied({0.06, 0.5}));
  EXPECT_FALSE(field.Occupied({5.0, 5.0}));  // outside the map
  g.cells.assign(40 * 40, -1);
  g.cells[0] = 0;
  EXPECT_LT(DistanceField(g).Distance({-0.975, -0.975}), 0.1);
  const DistanceField open(g, 50, false);  // unknown is free: no obstacle at all
  EXPECT_NEAR(open.Distance({0.0, 0.0}), std::hypot(40, 40) * 0.05, 1e-12);
}

TEST(DistanceField, RefusesBadGrids) {
  OccupancyGrid g;
  g.width = 4;
  g.height = 4;
  g.cells.assign(15, 0);
  EXPECT_THROW(DistanceField{g}, std::invalid_argument);  // 15 values for 16 cells
  g.cells.assign(16, 0);
  g.resolution = 0.0;
  EXPECT_THROW(DistanceField{g}, std::invalid_argument);
  g.resolution = 0.1;
  g.width = 1;
  EXPECT_THROW(DistanceField{g}, std::invalid_argument);
}

}  // namespace
}  // namespace sigmaplan
