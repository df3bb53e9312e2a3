#include "planner/global_path.h"

#include <cmath>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "planner/rollout.h"
#include "planner/rollout_batch.h"

namespace sigmaplan {
namespace {

constexpr double kTight = 1e-12;

// Brute force: the distance from p to the polyline by dense sampling.
double SampledDistance(const Eigen::Matrix2Xd& path, const Eigen::Vector2d& p) {
  double best = (path.col(0) - p).norm();
  for (int i = 0; i + 1 < path.cols(); ++i) {
    for (int s = 0; s <= 10000; ++s) {
      const Eigen::Vector2d q = path.col(i) + (path.col(i + 1) - path.col(i)) * (s / 10000.0);
      best = std::min(best, (q - p).norm());
    }
  }
  return best;
}

// The smallest clearance along a polyline, sampled every 1 cm.
double PathClearance(const std::vector<Eigen::Vector2d>& path, const std::vector<Circle>& discs) {
  double best = 1e9;
  for (std::size_t i = 0; i + 1 < path.size(); ++i) {
    const double len = (path[i + 1] - path[i]).norm();
    for (int s = 0; s <= len / 0.01; ++s) {
      const Eigen::Vector2d q = path[i] + (path[i + 1] - path[i]) * (s * 0.01 / len);
      for (const Circle& c : discs) best = std::min(best, (q - c.center).norm() - c.radius);
    }
  }
  return best;
}

double Length(const std::vector<Eigen::Vector2d>& path) {
  double l = 0.0;
  for (std::size_t i = 0; i + 1 < path.size(); ++i) l += (path[i + 1] - path[i]).norm();
  return l;
}

TEST(GlobalPath, ProgressFollowsTheRobotAndNeverGoesBack) {
  GlobalPath path({{0, 0}, {4, 0}, {4, 4}});
  EXPECT_NEAR(path.length(), 8.0, kTight);
  path.Advance({1.0, 0.3}, 4.0);
  EXPECT_NEAR(path.progress(), 1.0, kTight);
  path.Advance({0.2, -0.5}, 4.0);  // pushed back: the progress stays
  EXPECT_NEAR(path.progress(), 1.0, kTight);
  path.Advance({4.5, 2.0}, 4.0);  // beyond the window: as far as it reaches
  EXPECT_NEAR(path.progress(), 5.0, kTight);
  path.Advance({4.5, 2.0}, 4.0);  // the second leg, 2 m up it
  EXPECT_NEAR(path.progress(), 6.0, kTight);
  EXPECT_TRUE(path.At(7.0).isApprox(Eigen::Vector2d(4, 3)));
  EXPECT_TRUE(path.At(100.0).isApprox(Eigen::Vector2d(4, 4)));
}

TEST(GlobalPath, WindowKeepsALaterPassOutOfReach) {
  // Out along y = 0 and back along y = 0.5: a robot near the start must not
  // jump to the way back, 9.5 m further along.
  GlobalPath path({{0, 0}, {5, 0}, {5, 0.5}, {0, 0.5}});
  path.Advance({0.5, 0.45}, 4.0);
  EXPECT_LT(path.progress(), 1.0);
}

TEST(GlobalPath, LocalPathIsEvenlySpacedAndEndsAtTheLookaheadOrTheEnd) {
  GlobalPath path({{0, 0}, {10, 0}});
  path.Advance({2, 1}, 4.0);
  const Eigen::Matrix2Xd local = path.Local(3.0, 4);
  ASSERT_EQ(local.cols(), 4);
  for (int k = 0; k < 4; ++k) EXPECT_TRUE(local.col(k).isApprox(Eigen::Vector2d(2.0 + k, 0)));
  path.Advance({5.0, 0}, 4.0);
  path.Advance({9.5, 0}, 8.0);
  EXPECT_NEAR(path.progress(), 9.5, kTight);
  EXPECT_TRUE(path.Local(3.0, 4).col(3).isApprox(Eigen::Vector2d(10, 0)));
}

TEST(GlobalPath, RefusesNoPointsAndNonFinitePoints) {
  EXPECT_THROW(GlobalPath({}), std::invalid_argument);
  EXPECT_THROW(GlobalPath({{0, 0}, {NAN, 1}}), std::invalid_argument);
  const GlobalPath one({{1, 2}, {1, 2}});  // repeats dropped: one point
  EXPECT_EQ(one.points().size(), 1u);
  EXPECT_EQ(one.length(), 0.0);
}

TEST(PolylineDistance, EqualsDenseSamplingInDoubleAndFloat) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-3.0, 3.0);
  std::printf("seed 7\n");
  Eigen::Matrix2Xd path(2, 6);
  for (int k = 0; k < 6; ++k) path.col(k) = Eigen::Vector2d(u(rng), u(rng));
  PolylineDistance<double> d;
  PolylineDistance<float> f;
  d.Set(path);
  f.Set(path);
  for (int i = 0; i < 200; ++i) {
    const Eigen::Vector2d p(u(rng), u(rng));
    const double expected = SampledDistance(path, p);
    // Sampling every 1e-4 of a segment of <= 8.5 m errs by < 1e-3 m.
    EXPECT_NEAR(d(p.x(), p.y()), expected, 1e-3);
    EXPECT_NEAR(f(static_cast<float>(p.x()), static_cast<float>(p.y())), d(p.x(), p.y()), 1e-5);
  }
  // The rest of the path from the nearest point: the third segment's
  // middle leaves half of it and the last two.
  const Eigen::Vector2d mid = 0.5 * (path.col(2) + path.col(3));
  double to_go;
  d.Nearest(mid.x(), mid.y(), &to_go);
  double rest = 0.5 * (path.col(3) - path.col(2)).norm();
  for (int k = 3; k < 5; ++k) rest += (path.col(k + 1) - path.col(k)).norm();
  EXPECT_NEAR(to_go, rest, 1e-12);
  Eigen::Matrix2Xd point(2, 1);
  point << 1.0, 1.0;
  d.Set(point);
  EXPECT_NEAR(d.Nearest(4.0, 5.0, &to_go), 5.0, kTight);
  EXPECT_EQ(to_go, 0.0);
}

TEST(GridPath, FreeSpaceIsOneStraightLine) {
  std::vector<Eigen::Vector2d> path;
  std::string error;
  ASSERT_TRUE(PlanGridPath({0, 0}, {5, 3}, {}, nullptr, {}, &path, &error)) << error;
  ASSERT_EQ(path.size(), 2u);
  EXPECT_EQ(path.front(), Eigen::Vector2d(0, 0));
  EXPECT_EQ(path.back(), Eigen::Vector2d(5, 3));
}

TEST(GridPath, GoesAroundADiscKeepingTheInflation) {
  const std::vector<Circle> discs{{{2.5, 0.0}, 1.0}};
  GridPathParams params;
  params.robot_radius = 0.3;
  params.inflation = 0.4;
  std::vector<Eigen::Vector2d> path;
  std::string error;
  ASSERT_TRUE(PlanGridPath({0, 0}, {5, 0}, discs, nullptr, params, &path, &error)) << error;
  // A grid path keeps the inflation to within a cell's half-diagonal.
  EXPECT_GT(PathClearance(path, discs), params.inflation - 0.075);
  // The shortest way around a disc of radius R = 1.4 (inflated) between two
  // points 2.5 m from its centre: two tangents and an arc,
  // 2 sqrt(2.5² - R²) + R (pi - 2 acos(R / 2.5)) = 5.44 m.
  const double r = 1.4;
  const double shortest = 2.0 * std::sqrt(2.5 * 2.5 - r * r) + r * (M_PI - 2.0 * std::acos(r / 2.5));
  EXPECT_GT(Length(path), shortest - 0.05);
  EXPECT_LT(Length(path), shortest + 0.25);
}

TEST(GridPath, NamesABlockedWayAStartAndAGoalInAnObstacle) {
  // A ring of discs round the goal.
  std::vector<Circle> ring;
  for (int k = 0; k < 24; ++k) {
    const double a = 2.0 * M_PI * k / 24;
    ring.push_back({{5.0 + 2.0 * std::cos(a), 2.0 * std::sin(a)}, 0.4});
  }
  GridPathParams params;
  params.robot_radius = 0.3;
  params.inflation = 0.4;
  std::vector<Eigen::Vector2d> path;
  std::string error;
  EXPECT_FALSE(PlanGridPath({0, 0}, {5, 0}, ring, nullptr, params, &path, &error));
  EXPECT_NE(error.find("no way from (0.000, 0.000) to (5.000, 0.000)"), std::string::npos) << error;
  EXPECT_TRUE(path.empty());
  EXPECT_FALSE(PlanGridPath({5, 2}, {0, 0}, ring, nullptr, params, &path, &error));
  EXPECT_NE(error.find("the start (5.000, 2.000) is in an obstacle"), std::string::npos) << error;
  EXPECT_FALSE(PlanGridPath({0, 0}, {7, 0}, ring, nullptr, params, &path, &error));
  EXPECT_NE(error.find("the goal (7.000, 0.000) is in an obstacle"), std::string::npos) << error;
  params.resolution = 0.0;
  EXPECT_FALSE(PlanGridPath({0, 0}, {1, 0}, {}, nullptr, params, &path, &error));
  EXPECT_NE(error.find("invalid parameters"), std::string::npos);
}

TEST(GridPath, FollowsAMapCorridor) {
  // A 6 x 4 m room split by a wall at x = 3 with a door at y in [2.5, 3.5].
  OccupancyGrid grid;
  grid.resolution = 0.05;
  grid.width = 120;
  grid.height = 80;
  grid.cells.assign(120 * 80, 0);
  for (int j = 0; j < 80; ++j) {
    for (int i = 0; i < 120; ++i) {
      const bool border = i == 0 || j == 0 || i == 119 || j == 79;
      const bool wall = i == 60 && !(j >= 50 && j < 70);
      if (border || wall) grid.cells[j * 120 + i] = 100;
    }
  }
  const DistanceField map(grid);
  GridPathParams params;
  params.robot_radius = 0.2;
  params.inflation = 0.3;
  std::vector<Eigen::Vector2d> path;
  std::string error;
  ASSERT_TRUE(PlanGridPath({1.5, 1.0}, {4.5, 1.0}, {}, &map, params, &path, &error)) << error;
  bool through_door = false;
  for (std::size_t i = 0; i + 1 < path.size(); ++i) {
    for (int s = 0; s <= 100; ++s) {
      const Eigen::Vector2d q = path[i] + (path[i + 1] - path[i]) * (s / 100.0);
      EXPECT_GT(map.Distance(q), params.robot_radius) << q.transpose();
      if (std::abs(q.x() - 3.0) < 0.05) through_door |= q.y() > 2.5 && q.y() < 3.5;
    }
  }
  EXPECT_TRUE(through_door);
}

TEST(PathFollower, HandsOutTheLocalPathAndNothingWithoutAPath) {
  PathFollowingParams params;
  params.lookahead = 1.5;
  params.local_points = 4;
  PathFollower follower(params, 0.3, {{{2.5, 0.0}, 1.0}}, nullptr);
  EXPECT_EQ(follower.Update({0, 0}).cols(), 0);
  std::string error;
  ASSERT_TRUE(follower.PlanPath({0, 0}, {5, 0}, &error)) << error;
  const Eigen::Matrix2Xd local = follower.Update({0, 0});
  ASSERT_EQ(local.cols(), 4);
  EXPECT_NEAR((local.col(3) - local.col(0)).norm(), 1.5, 0.2);  // a chord of the path
  EXPECT_TRUE(local.col(0).isApprox(Eigen::Vector2d(0, 0)));
  follower.SetPath({{0, 0}, {0, 3}});
  EXPECT_TRUE(follower.Update({0, 1}).col(3).isApprox(Eigen::Vector2d(0, 2.5)));
  EXPECT_FALSE(follower.PlanPath({2.5, 0.0}, {5, 0}, &error));
  EXPECT_FALSE(follower.has_path());
  params.local_points = 1;
  EXPECT_THROW(PathFollower(params, 0.3, {}, nullptr), std::invalid_argument);
}

// The rollouts' goal term with a local path: the way to its end along it
// (the distance to it plus the rest of it) plus the weight times the
// distance to it, in both evaluators.
TEST(PathCost, ReferenceAndBatchedAgreeWithTheDefinition) {
  PlannerParams p;
  p.mppi.samples = 16;
  p.mppi.horizon = 10;
  p.cost.linear_goal = true;
  p.cost.goal_weight = 1.0;
  p.path_following.weight = 3.0;
  Eigen::Matrix2Xd local(2, 3);
  local << 0.0, 1.0, 1.0,  //
      0.0, 0.0, 1.0;
  PolylineDistance<double> d;
  d.Set(local);
  const Eigen::Vector2d q(2.0, 0.5);
  p.cost.goal = local.col(2);
  // Nearest (1, 0.5): 1 m off the path, 0.5 m of it to go.
  double to_go;
  EXPECT_NEAR(d.Nearest(q.x(), q.y(), &to_go), 1.0, kTight);
  EXPECT_NEAR(to_go, 0.5, kTight);
  EXPECT_NEAR(GoalAndPathCost(p.cost, nullptr, 3.0, &d, q), 1.5 + 3.0 * 1.0, kTight);

  RolloutEvaluator reference(p, AgentModelParams{}, {});
  BatchRolloutEvaluator batched(p, AgentModelParams{}, {});
  RolloutInput in{Eigen::Vector3d::Zero(), {}, Eigen::Matrix2Xd::Zero(2, 10), local.col(2), 1, 0,
                  local};
  reference.SetInput(in);
  batched.SetInput(in);
  ControlSamples samples;
  samples.ux = Eigen::ArrayXXd::Constant(16, 10, 1.0);
  samples.uy = Eigen::ArrayXXd::Constant(16, 10, 0.5);
  std::vector<double> a(16), b(16);
  reference.Evaluate(samples, 0, 16, a.data(), nullptr);
  batched.Evaluate(samples, 0, 16, b.data(), nullptr);
  // By hand: the robot moves (1, 0.5) m/s for 10 steps of dt.
  auto term = [&](const Eigen::Vector2d& r) {
    double rest;
    const double off = d.Nearest(r.x(), r.y(), &rest);
    return off + rest + 3.0 * off;
  };
  double expected = 0.0;
  for (int k = 1; k <= 10; ++k) expected += term(Eigen::Vector2d(1.0, 0.5) * (k * p.mppi.dt));
  expected += term(Eigen::Vector2d(0.5, 0.25));  // terminal
  EXPECT_NEAR(a[0], expected, 1e-9);
  EXPECT_NEAR(b[0], a[0], 1e-9);
}

}  // namespace
}  // namespace sigmaplan
