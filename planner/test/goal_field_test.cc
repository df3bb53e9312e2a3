#include "planner/goal_field.h"

#include <cmath>
#include <iostream>
#include <stdexcept>

#include <gtest/gtest.h>

#include "predictor/test/test_maps.h"

namespace sigmaplan {
namespace {

// Second-order fast marching from exact values next to the goal: within
// 0.03 m of the straight distance (the reference, exact) up to 5 m away
// (measured); the tolerance is half a cell.
constexpr double kFreeSpaceTolerance = 0.05;  // [m]
// Around a disc the reference is the exact shortest path (two tangents and
// the arc between them, below); the disc's boundary on the grid is off by up
// to a cell (0.1 m; measured 0.12 m in all).
constexpr double kAroundDiscTolerance = 0.15;  // [m]

TEST(GoalField, EqualsTheStraightDistanceInFreeSpace) {
  const Eigen::Vector2d goal(1.23, -0.47);
  const GoalField field(goal, {}, GoalFieldParams{});
  double worst = 0.0;
  for (double a = 0.0; a < 2.0 * M_PI; a += 0.1) {
    for (double r : {0.05, 0.5, 2.0, 5.0}) {
      const Eigen::Vector2d p = goal + r * Eigen::Vector2d(std::cos(a), std::sin(a));
      worst = std::max(worst, std::abs(field.Distance(p) - r));
    }
  }
  std::cout << "free space: worst error " << worst << " m\n";
  EXPECT_LE(worst, kFreeSpaceTolerance);
  EXPECT_NEAR(field.Distance(goal), 0.0, 1e-12);
}

// The shortest path from p to g around a disc (centre c, radius R) that
// blocks the segment: the tangent from p, the arc, the tangent to g.
double AroundDisc(const Eigen::Vector2d& p, const Eigen::Vector2d& g, const Eigen::Vector2d& c,
                  double r) {
  const double dp = (p - c).norm(), dg = (g - c).norm();
  const double angle = std::acos((p - c).dot(g - c) / (dp * dg));
  return std::sqrt(dp * dp - r * r) + std::sqrt(dg * dg - r * r) +
         r * (angle - std::acos(r / dp) - std::acos(r / dg));
}

TEST(GoalField, GoesAroundAnInflatedDisc) {
  const Eigen::Vector2d goal(4.0, 0.0), centre(0.0, 0.0);
  GoalFieldParams params;
  params.inflation = 0.3;
  const GoalField field(goal, {Circle{centre, 0.7}}, params);
  double worst = 0.0;
  for (const Eigen::Vector2d& p : {Eigen::Vector2d(-4.0, 0.0), Eigen::Vector2d(-3.0, 0.4),
                                  Eigen::Vector2d(-2.0, -0.5), Eigen::Vector2d(-1.5, 0.0)}) {
    const double want = AroundDisc(p, goal, centre, 1.0);
    worst = std::max(worst, std::abs(field.Distance(p) - want));
    EXPECT_GT(field.Distance(p), (p - goal).norm() + 0.05) << p.transpose();
  }
  std::cout << "around a disc: worst error " << worst << " m\n";
  EXPECT_LE(worst, kAroundDiscTolerance);
}

// Two discs 0.34 m apart with the robot's 0.3 m radius: no way through the
// gap, the way round is longer; with a thin robot the gap is open.
TEST(GoalField, ClosesAGapNarrowerThanTheRobot) {
  const Eigen::Vector2d goal(5.0, 0.0), before(-4.0, 0.0);
  const std::vector<Circle> discs{Circle{{0.0, 0.67}, 0.5}, Circle{{0.0, -0.67}, 0.5}};
  GoalFieldParams wide, thin;
  wide.inflation = 0.3;
  thin.inflation = 0.05;
  const double straight = (goal - before).norm();
  EXPECT_NEAR(GoalField(goal, discs, thin).Distance(before), straight, kFreeSpaceTolerance);
  EXPECT_GT(GoalField(goal, discs, wide).Distance(before), straight + 0.2);
}

TEST(GoalField, IsFiniteInsideObstaclesAndLeavesThemDownhill) {
  const Eigen::Vector2d goal(3.0, 0.0);
  const GoalField field(goal, {Circle{{0.0, 0.0}, 1.0}}, GoalFieldParams{});
  const double centre = field.Distance({0.0, 0.0});
  EXPECT_TRUE(std::isfinite(centre));
  EXPECT_GT(centre, field.Distance({1.2, 0.0}));  // towards the goal, out of it
}

TEST(GoalField, OutsideTheGridAddsTheStraightRest) {
  const Eigen::Vector2d goal(0.0, 0.0);
  GoalFieldParams params;
  params.margin = 2.0;
  const GoalField field(goal, {}, params);
  // (10, 0) is 8 m past the grid's edge at x = 2.
  EXPECT_NEAR(field.Distance({10.0, 0.0}), 10.0, kFreeSpaceTolerance);
  EXPECT_NEAR(field.Distance({10.0, 0.0}) - field.Distance({2.0, 0.0}), 8.0, 1e-9);
  EXPECT_TRUE(std::isnan(field.Distance({std::nan(""), 0.0})));
}

TEST(GoalField, FloatLookupFollowsTheDoubleOne) {
  const GoalField field({1.0, 2.0}, {Circle{{0.0, 0.0}, 1.0}}, GoalFieldParams{});
  for (double x = -5.0; x <= 5.0; x += 0.37) {
    for (double y = -5.0; y <= 5.0; y += 0.41) {
      const double d = field.Distance({x, y});
      EXPECT_NEAR(field.Lookup<float>(static_cast<float>(x), static_cast<float>(y)), d,
                  1e-5 * (1.0 + d));
    }
  }
}

TEST(GoalField, NodesPredictsTheGridAndFlagsNonFiniteInput) {
  GoalFieldParams params;  // 0.1 m, margin 6 m
  const GoalField field({0.0, 0.0}, {}, params);
  EXPECT_EQ(GoalField::Nodes({0.0, 0.0}, {}, params),
            static_cast<double>(field.nx()) * static_cast<double>(field.ny()));
  EXPECT_GT(GoalField::Nodes({1e6, 0.0}, {Circle{{0.0, 0.0}, 1.0}}, params),
            static_cast<double>(kMaxGoalFieldNodes));
  EXPECT_TRUE(std::isinf(GoalField::Nodes({std::nan(""), 0.0}, {}, params)));
}

TEST(GoalField, RefusesBadParameters) {
  GoalFieldParams zero;
  zero.resolution = 0.0;
  EXPECT_THROW(GoalField({0, 0}, {}, zero), std::invalid_argument);
  GoalFieldParams fine;
  fine.resolution = 1e-4;  // 1.2e5 x 1.2e5 nodes
  EXPECT_THROW(GoalField({0, 0}, {}, fine), std::invalid_argument);
  EXPECT_THROW(GoalField({std::nan(""), 0}, {}, GoalFieldParams{}), std::invalid_argument);
  GoalFieldParams slow;
  slow.obstacle_slowness = 0.5;
  EXPECT_THROW(GoalField({0, 0}, {}, slow), std::invalid_argument);
}

// A wall on a map is an obstacle like a circle: the distance from behind
// it goes around its end.
TEST(GoalField, GoesAroundTheWallsOfAMap) {
  OccupancyGrid g = testing::FreeGrid(0.05, {-5.0, -5.0}, 200, 200);
  for (int j = 0; j < 140; ++j) g.cells[j * 200 + 100] = 100;  // x in [0, 0.05), y < 2
  const DistanceField map(g);
  GoalFieldParams params;
  params.inflation = 0.2;
  const GoalField field({2.0, 0.0}, {}, params, &map);
  const GoalField open({2.0, 0.0}, {}, params);
  const Eigen::Vector2d behind(-2.0, 0.0);
  EXPECT_NEAR(open.Distance(behind), 4.0, 0.05);
  // Around the wall's end (0.025, 2.0) inflated by 0.2: at least the two legs.
  const double around = (Eigen::Vector2d(0.0, 2.2) - behind).norm() * 2.0;
  EXPECT_GT(field.Distance(behind), around - 0.1);
  EXPECT_LT(field.Distance(behind), around + 0.3);
}

}  // namespace
}  // namespace sigmaplan
