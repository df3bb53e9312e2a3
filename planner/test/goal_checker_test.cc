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
  try {
    GoalChecker({0.2, 4.0, 2.0});
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()).rfind("goal_yaw_tolerance must be", 0), 0u) << e.what();
  }
}

}  // namespace
}  // namespace sigmaplan
