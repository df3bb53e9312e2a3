#include "planner/goal_checker.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

namespace sigmaplan {
namespace {

constexpr double kTight = 1e-12;  ///< exact arithmetic on small angles

TEST(GoalChecker, ApproachingUntilWithinTheTolerance) {
  GoalChecker checker({0.25, -1.0, 2.0});
  const Goal goal{{1.0, 2.0}, std::nullopt};
  const auto kind = RobotKind::kSingleIntegrator;
  EXPECT_EQ(checker.Update(kind, {1.0, 2.26, 0.0}, goal), GoalState::kApproaching);
  EXPECT_EQ(checker.Update(kind, {1.0, 2.25, 0.0}, goal), GoalState::kReached);  // boundary: in
}

TEST(GoalChecker, ReachedLatchesUntilReset) {
  GoalChecker checker({0.2, -1.0, 2.0});
  const Goal goal{{0.0, 0.0}, std::nullopt};
  const auto kind = RobotKind::kSingleIntegrator;
  ASSERT_EQ(checker.Update(kind, {0.1, 0.0, 0.0}, goal), GoalState::kReached);
  // Pushed away afterwards (a person, odometry drift): still done.
  EXPECT_EQ(checker.Update(kind, {3.0, 0.0, 0.0}, goal), GoalState::kReached);
  checker.Reset();
  EXPECT_EQ(checker.Update(kind, {3.0, 0.0, 0.0}, goal), GoalState::kApproaching);
}

TEST(GoalChecker, UnicycleTurnsToTheGoalHeadingThenStops) {
  GoalChecker checker({0.2, 0.1, 2.0});
  const Goal goal{{0.0, 0.0}, M_PI / 2};
  const auto kind = RobotKind::kUnicycle;
  EXPECT_EQ(checker.Update(kind, {0.1, 0.0, 0.0}, goal), GoalState::kTurning);
  // The xy part latched: drifting out while turning does not undo it.
  EXPECT_EQ(checker.Update(kind, {0.3, 0.0, 1.0}, goal), GoalState::kTurning);
  EXPECT_EQ(checker.Update(kind, {0.3, 0.0, M_PI / 2 - 0.09}, goal), GoalState::kReached);
}

TEST(GoalChecker, HeadingIgnoredWithoutToleranceOrForASingleIntegrator) {
  const Goal goal{{0.0, 0.0}, M_PI};
  GoalChecker no_tolerance({0.2, -1.0, 2.0});
  EXPECT_EQ(no_tolerance.Update(RobotKind::kUnicycle, {0.0, 0.0, 0.0}, goal), GoalState::kReached);
  GoalChecker integrator({0.2, 0.1, 2.0});
  EXPECT_EQ(integrator.Update(RobotKind::kSingleIntegrator, {0.0, 0.0, 0.0}, goal),
            GoalState::kReached);
}

TEST(GoalChecker, TurnCommandTakesTheShortWayAndIsBounded) {
  GoalChecker checker({0.2, 0.1, 2.0});
  RobotParams robot;
  robot.kind = RobotKind::kUnicycle;
  robot.u_max = {1.0, 0.5};
  // Heading 170 deg, goal -170 deg: 20 deg to the left (positive omega).
  const double from = 170.0 * M_PI / 180.0, to = -170.0 * M_PI / 180.0;
  const Eigen::Vector2d small =
      GoalChecker({0.2, 0.1, 1.0}).TurnCommand(robot, {0.0, 0.0, from}, {{0.0, 0.0}, to});
  EXPECT_EQ(small.x(), 0.0);
  EXPECT_NEAR(small.y(), 20.0 * M_PI / 180.0, kTight);
  const Eigen::Vector2d big = checker.TurnCommand(robot, {0.0, 0.0, 0.0}, {{0.0, 0.0}, -2.0});
  EXPECT_EQ(big.y(), -0.5);  // clipped to u_max
  EXPECT_EQ(checker.TurnCommand(robot, {0.0, 0.0, 0.0}, {{0.0, 0.0}, std::nullopt}),
            Eigen::Vector2d::Zero());
}

TEST(GoalChecker, GivesWayToAPersonComingThenChecksTheGoalAgain) {
  GoalChecker checker({0.2, -1.0, 2.0});
  const Goal goal{{0.0, 0.0}, std::nullopt};
  const auto kind = RobotKind::kSingleIntegrator;
  // Not reached yet: a person coming changes nothing (MPPI drives anyway).
  EXPECT_EQ(checker.Update(kind, {1.0, 0.0, 0.0}, goal, true), GoalState::kApproaching);
  ASSERT_EQ(checker.Update(kind, {0.1, 0.0, 0.0}, goal), GoalState::kReached);
  EXPECT_EQ(checker.Update(kind, {0.1, 0.0, 0.0}, goal, true), GoalState::kGivingWay);
  EXPECT_EQ(checker.Update(kind, {0.6, 0.0, 0.0}, goal, true), GoalState::kGivingWay);
  // They are past: out of the tolerance, back to the goal, then reached.
  EXPECT_EQ(checker.Update(kind, {0.6, 0.0, 0.0}, goal), GoalState::kApproaching);
  EXPECT_EQ(checker.Update(kind, {0.6, 0.0, 0.0}, goal, true), GoalState::kApproaching);
  EXPECT_EQ(checker.Update(kind, {0.15, 0.0, 0.0}, goal), GoalState::kReached);
  // Given way without leaving the tolerance: reached again at once.
  EXPECT_EQ(checker.Update(kind, {0.15, 0.0, 0.0}, goal, true), GoalState::kGivingWay);
  EXPECT_EQ(checker.Update(kind, {0.1, 0.0, 0.0}, goal), GoalState::kReached);
}

// Robot radius 0.3, person radius 0.25, margin 0.2: "into the robot" is a
// centre closer than 0.75 m within give_way_time = 2 s.
TEST(PersonComing, StraightLineClosestApproachWithinTheTime) {
  const GoalCheckerParams params{0.2, -1.0, 2.0, 2.0, 0.2};
  CostParams cost;
  cost.robot_radius = 0.3;
  cost.agent_radius = 0.25;
  const Eigen::Vector2d robot(1.0, 1.0);
  auto person = [&](Eigen::Vector2d offset, Eigen::Vector2d velocity) {
    AgentBelief b;
    b.mean = robot + offset;
    b.velocity = velocity;
    return std::vector<AgentBelief>{b};
  };
  // Head-on at 1 m/s from 2.7 m: 0.7 m away after 2 s (in); from 2.8 m,
  // 0.8 m (out).
  EXPECT_TRUE(PersonComing(params, cost, robot, person({2.7, 0.0}, {-1.0, 0.0})));
  EXPECT_FALSE(PersonComing(params, cost, robot, person({2.8, 0.0}, {-1.0, 0.0})));
  // Giving way already: walking towards the robot from within 0.75 + 4 m
  // (twice the time at 1 m/s), whatever their heading; not once past or away.
  EXPECT_TRUE(PersonComing(params, cost, robot, person({4.7, 0.0}, {-0.8, 0.6}), true));
  EXPECT_FALSE(PersonComing(params, cost, robot, person({2.7, 0.0}, {-0.8, 0.6})));
  EXPECT_FALSE(PersonComing(params, cost, robot, person({4.8, 0.0}, {-0.8, 0.6}), true));
  EXPECT_FALSE(PersonComing(params, cost, robot, person({1.0, 0.0}, {0.0, 1.0}), true));
  // Passing beside: the closest approach is the lateral offset.
  EXPECT_TRUE(PersonComing(params, cost, robot, person({1.0, 0.74}, {-1.0, 0.0})));
  EXPECT_FALSE(PersonComing(params, cost, robot, person({1.0, 0.76}, {-1.0, 0.0})));
  // Within reach and coming closer: in. Walking away from within reach,
  // standing there or drifting slower than kGiveWayMinSpeed: out (they
  // walk into no one).
  EXPECT_TRUE(PersonComing(params, cost, robot, person({0.7, 0.0}, {-0.3, 0.0})));
  EXPECT_FALSE(PersonComing(params, cost, robot, person({0.7, 0.0}, {1.0, 0.0})));
  EXPECT_FALSE(PersonComing(params, cost, robot, person({0.0, -0.7}, {0.0, 0.0})));
  EXPECT_FALSE(PersonComing(params, cost, robot, person({0.7, 0.0}, {-0.29, 0.0})));
  // Their own radius where the belief has one: 0.5 m reaches 1.0 m, so
  // from 2.95 m at 1 m/s (0.95 m after 2 s).
  std::vector<AgentBelief> big = person({2.95, 0.0}, {-1.0, 0.0});
  EXPECT_FALSE(PersonComing(params, cost, robot, big));
  big[0].radius = 0.5;
  EXPECT_TRUE(PersonComing(params, cost, robot, big));
  // Non-finite beliefs are not people coming; give_way_time 0 never gives way.
  EXPECT_FALSE(PersonComing(params, cost, robot, person({NAN, 0.0}, {-1.0, 0.0})));
  EXPECT_FALSE(PersonComing(params, cost, robot, person({2.0, 0.0}, {-INFINITY, 0.0})));
  const GoalCheckerParams off{0.2, -1.0, 2.0, 0.0, 0.2};
  EXPECT_FALSE(PersonComing(off, cost, robot, person({0.5, 0.0}, {-1.0, 0.0})));
  EXPECT_FALSE(PersonComing(params, cost, robot, {}));
}

TEST(GoalChecker, AngleDifferenceWraps) {
  EXPECT_NEAR(AngleDifference(0.1, 2 * M_PI - 0.1), 0.2, kTight);
  EXPECT_NEAR(AngleDifference(-3.0, 3.0), 2 * M_PI - 6.0, kTight);
  EXPECT_NEAR(AngleDifference(1.5 * M_PI, 0.0), -0.5 * M_PI, kTight);
}

TEST(GoalChecker, RejectsBadParameters) {
  EXPECT_THROW(GoalChecker({0.0, -1.0, 2.0}), std::invalid_argument);
  EXPECT_THROW(GoalChecker({NAN, -1.0, 2.0}), std::invalid_argument);
  EXPECT_THROW(GoalChecker({0.2, 4.0, 2.0}), std::invalid_argument);
  EXPECT_THROW(GoalChecker({0.2, 0.0, 2.0}), std::invalid_argument);
  EXPECT_THROW(GoalChecker({0.2, 0.1, -1.0}), std::invalid_argument);
  EXPECT_THROW(GoalChecker({0.2, 0.1, 2.0, -0.1, 0.2}), std::invalid_argument);
  EXPECT_THROW(GoalChecker({0.2, 0.1, 2.0, INFINITY, 0.2}), std::invalid_argument);
  EXPECT_THROW(GoalChecker({0.2, 0.1, 2.0, 2.0, NAN}), std::invalid_argument);
  try {
    GoalChecker({0.2, 4.0, 2.0});
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()).rfind("goal_yaw_tolerance must be", 0), 0u) << e.what();
  }
}

}  // namespace
}  // namespace sigmaplan
