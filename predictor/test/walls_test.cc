#include "predictor/walls.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <random>
#include <stdexcept>

namespace sigmaplan {
namespace {

constexpr double kResolution = 0.05;
/// How far the drawn wall's boundary may lie from where its line and
/// thickness put it: the cells within resolution / sqrt(2) of a line are
/// drawn, and the field measures to a cell's boundary (walls.h).
constexpr double kCellTolerance = 1.5 * kResolution;

/// [m] from p to the segment a-b (written out here, independently).
double ToSegment(const Eigen::Vector2d& p, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  const double t = std::clamp((p - a).dot(b - a) / (b - a).squaredNorm(), 0.0, 1.0);
  return (p - a - t * (b - a)).norm();
}

DistanceField FieldOf(const std::vector<Wall>& walls, double margin = 2.0) {
  OccupancyGrid grid = GridAround(walls, kResolution, margin);
  DrawWalls(walls, &grid);
  return DistanceField(grid);
}

// Random segments, random points: the field is the distance to the line
// less half the thickness, to a cell.
TEST(Walls, SegmentDistanceAgainstGeometry) {
  constexpr std::uint32_t kSeed = 20261220;
  std::cout << "seed " << kSeed << "\n";
  std::mt19937 rng(kSeed);
  std::uniform_real_distribution<double> u(-3.0, 3.0);
  for (int trial = 0; trial < 30; ++trial) {
    const Eigen::Vector2d a(u(rng), u(rng)), b(u(rng), u(rng));
    const double thickness = trial % 2 == 0 ? 0.0 : 0.4;
    const DistanceField field = FieldOf({{{a, b}, false, thickness}});
    for (int k = 0; k < 50; ++k) {
      const Eigen::Vector2d p(u(rng), u(rng));
      const double d = ToSegment(p, a, b);
      // Near the line the cells' staircase dominates; beyond the grid (2 m
      // around the wall) the field only bounds the distance.
      if (d < 0.3 || d > 1.9) continue;
      EXPECT_NEAR(field.Distance(p), d - 0.5 * thickness, kCellTolerance)
          << "trial " << trial << " point " << p.transpose();
    }
  }
}

// A line leaves no gap: every point on it is in an occupied cell, however
// steep it runs.
TEST(Walls, LinesHaveNoGaps) {
  const std::vector<Wall> walls{{{{-1.0, -1.0}, {1.0, 0.37}, {1.2, 1.9}}}};
  OccupancyGrid grid = GridAround(walls, kResolution, 0.5);
  DrawWalls(walls, &grid);
  const DistanceField field(grid);
  for (std::size_t s = 0; s + 1 < walls[0].points.size(); ++s) {
    for (int k = 0; k <= 1000; ++k) {
      const Eigen::Vector2d p =
          walls[0].points[s] + (walls[0].points[s + 1] - walls[0].points[s]) * (k / 1000.0);
      ASSERT_TRUE(field.Occupied(p)) << p.transpose();
    }
  }
}

// A closed wall is a filled polygon; an open one with the same points is not.
TEST(Walls, ClosedWallsAreFilled) {
  const std::vector<Eigen::Vector2d> square{{0, 0}, {2, 0}, {2, 2}, {0, 2}};
  const DistanceField closed = FieldOf({{square, true, 0.0}});
  EXPECT_TRUE(closed.Occupied({1.0, 1.0}));
  EXPECT_LT(closed.Distance({1.0, 1.0}), 0.0);  // the field is not signed inside
  EXPECT_NEAR(closed.Distance({3.0, 1.0}), 1.0, kCellTolerance);
  const DistanceField open = FieldOf({{square, false, 0.0}});
  EXPECT_FALSE(open.Occupied({1.0, 1.0}));
  EXPECT_NEAR(open.Distance({1.0, 1.0}), 1.0, kCellTolerance);  // to the three sides
  // The open side (x = 0 from y = 2 down to 0) is free: 1 m to the others.
  EXPECT_NEAR(open.Distance({0.0, 1.0}), 1.0, kCellTolerance);
}

// Drawn into a map: parts outside it are left out, and what the map had stays.
TEST(Walls, DrawnIntoAGridClipped) {
  OccupancyGrid grid = GridAround({{{{0, 0}, {1, 1}}}}, kResolution, 0.0);
  grid.cells[0] = 100;
  DrawWalls({{{{-5.0, 0.5}, {5.0, 0.5}}}}, &grid);  // crosses the grid and beyond
  const DistanceField field(grid);
  EXPECT_TRUE(field.Occupied({0.5, 0.5}));
  EXPECT_TRUE(field.Occupied({0.01, 0.01}));
}

TEST(Walls, GridAroundRefusesBadInput) {
  EXPECT_THROW(GridAround({}, kResolution, 1.0), std::invalid_argument);
  EXPECT_THROW(GridAround({{{{0, 0}, {NAN, 1}}}}, kResolution, 1.0), std::invalid_argument);
  EXPECT_THROW(GridAround({{{{0, 0}, {1, 1}}}}, 0.0, 1.0), std::invalid_argument);
  EXPECT_THROW(GridAround({{{{0, 0}, {1e5, 1e5}}}}, kResolution, 1.0), std::invalid_argument);
  const OccupancyGrid g = GridAround({{{{0, 0}, {1, 2}}}}, kResolution, 1.0);
  EXPECT_NEAR(g.origin.x(), -1.0, 1e-12);
  EXPECT_NEAR(g.origin.y(), -1.0, 1e-12);
  EXPECT_GE(g.origin.x() + g.width * g.resolution, 2.0);
  EXPECT_GE(g.origin.y() + g.height * g.resolution, 3.0);
}

}  // namespace
}  // namespace sigmaplan
