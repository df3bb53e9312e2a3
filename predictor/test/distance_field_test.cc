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

// Away's direction is the gradient of the interpolated distance: against
// central differences of Distance (step 1e-6 m, inside one cell: the
// interpolant is smooth there; error of the difference ~1e-10), inside and
// outside the grid (seed printed); the lanes give the scalar values.
TEST(DistanceField, AwayIsTheGradientOfTheDistance) {
  constexpr std::uint32_t kSeed = 20261221;
  constexpr double kStep = 1e-6;         // [m]
  constexpr double kGradientTol = 1e-6;  // difference quotient: rounding / kStep
  std::cout << "seed " << kSeed << "\n";
  std::mt19937 rng(kSeed);
  OccupancyGrid g = testing::FreeGrid(0.1, {-1.0, 2.0}, 30, 20);
  for (int n = 0; n < 12; ++n) g.cells[rng() % g.cells.size()] = 100;
  const DistanceField field(g);
  // The grid covers x in [-1, 2], y in [2, 4]; the points reach past it.
  std::uniform_real_distribution<double> ux(-2.0, 3.0), uy(1.0, 5.0);
  constexpr int kLanes = 8;
  float xf[kLanes], yf[kLanes], df[kLanes], gxf[kLanes], gyf[kLanes];
  int checked = 0;
  for (int trial = 0; trial < 400; ++trial) {
    const double x = ux(rng), y = uy(rng);
    // Node lines are at cell centres: stay a step away from them.
    const double fx = (x - (g.origin.x() + 0.05)) / 0.1, fy = (y - (g.origin.y() + 0.05)) / 0.1;
    if (std::abs(fx - std::round(fx)) < 1e-3 || std::abs(fy - std::round(fy)) < 1e-3) continue;
    double d, gx, gy;
    field.Away(x, y, &d, &gx, &gy);
    EXPECT_EQ(d, field.Distance({x, y}));
    const double dx =
        (field.Distance({x + kStep, y}) - field.Distance({x - kStep, y})) / (2 * kStep);
    const double dy =
        (field.Distance({x, y + kStep}) - field.Distance({x, y - kStep})) / (2 * kStep);
    EXPECT_NEAR(gx, dx, kGradientTol) << x << ", " << y;
    EXPECT_NEAR(gy, dy, kGradientTol) << x << ", " << y;
    const int l = checked++ % kLanes;
    xf[l] = static_cast<float>(x);
    yf[l] = static_cast<float>(y);
    if (l == kLanes - 1) {
      field.AwayLanes<float, kLanes>(xf, yf, df, gxf, gyf);
      for (int q = 0; q < kLanes; ++q) {
        float d1, gx1, gy1;
        field.Away(xf[q], yf[q], &d1, &gx1, &gy1);
        EXPECT_EQ(df[q], d1);
        EXPECT_EQ(gxf[q], gx1);
        EXPECT_EQ(gyf[q], gy1);
      }
    }
  }
  EXPECT_GT(checked, 300);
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
