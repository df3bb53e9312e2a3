// When the robot has arrived: the goal check of a local controller (as
// Nav2's SimpleGoalChecker: the xy tolerance latches, then the heading).
#pragma once

#include <Eigen/Core>
#include <optional>

#include "planner/params.h"

namespace sigmaplan {

struct GoalCheckerParams {
  double xy_tolerance{0.2};    ///< [m], > 0: arrived within this distance
  double yaw_tolerance{-1.0};  ///< [rad], in (0, pi]; < 0: heading not checked
  double rotate_gain{2.0};     ///< [1/s], > 0: omega = gain * heading error while turning
};
/// Throws std::invalid_argument naming the field.
void ValidateGoalCheckerParams(const GoalCheckerParams& params);

/// Where the robot is to go: a position and, optionally, a heading.
struct Goal {
  Eigen::Vector2d position{Eigen::Vector2d::Zero()};  ///< [m] planning frame
  std::optional<double> yaw;                          ///< [rad] planning frame
};

enum class GoalState {
  kApproaching,  ///< farther than xy_tolerance: MPPI drives
  kTurning,      ///< within xy_tolerance, heading not yet: turn in place
  kReached,      ///< done: zero command until a new goal
};

class GoalChecker {
 public:
  /// Throws std::invalid_argument on invalid parameters.
  explicit GoalChecker(const GoalCheckerParams& params);

  /// A new goal: nothing latched.
  void Reset() {
    xy_reached_ = false;
    reached_ = false;
  }

  /// The state for the robot at `robot` [x, y, theta]. Once within
  /// xy_tolerance that part stays met (the robot may drift while turning);
  /// once reached, it stays reached until Reset. The heading is checked only
  /// where the goal has one, yaw_tolerance >= 0 and the robot can turn
  /// (unicycle): a single integrator keeps the heading it has.
  GoalState Update(RobotKind kind, const Eigen::Vector3d& robot, const Goal& goal);

  /// The in-place turn towards the goal's heading (unicycle u = (0, omega)),
  /// omega bounded by u_max; zero for a goal without heading.
  Eigen::Vector2d TurnCommand(const RobotParams& robot_params, const Eigen::Vector3d& robot,
                              const Goal& goal) const;

 private:
  GoalCheckerParams params_;
  bool xy_reached_{false};
  bool reached_{false};
};

/// a - b wrapped into [-pi, pi).
double AngleDifference(double a, double b);

}  // namespace sigmaplan
