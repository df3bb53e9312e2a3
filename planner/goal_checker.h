// When the robot has arrived: the goal check of a local controller (as
// Nav2's SimpleGoalChecker: the xy tolerance latches, then the heading).
#pragma once

#include <Eigen/Core>
#include <optional>
#include <vector>

#include "planner/params.h"
#include "planner/rollout.h"

namespace sigmaplan {

struct GoalCheckerParams {
  double xy_tolerance{0.2};    ///< [m], > 0: arrived within this distance
  double yaw_tolerance{-1.0};  ///< [rad], in (0, pi]; < 0: heading not checked
  double rotate_gain{2.0};     ///< [1/s], > 0: omega = gain * heading error while turning
  /// [s] >= 0: at the goal, how far ahead a person walking on at their
  /// belief's velocity is checked for walking into the robot (then it gives
  /// way, PersonComing); 0: the robot stays stopped whatever comes (Nav2).
  double give_way_time{2.0};
  /// [m] >= 0: "into the robot" is closer than the two bodies' radii plus this.
  double give_way_margin{0.2};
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
  kGivingWay,    ///< was reached, but a person is coming into the robot: MPPI drives
};

/// People slower than this [m/s] are standing: they walk into no one, and a
/// robot that gave way to them at its goal would never settle there.
inline constexpr double kGiveWayMinSpeed = 0.3;

/// Whether a person walks into a robot standing at `robot` within
/// give_way_time: they walk (kGiveWayMinSpeed or faster) towards it, and
/// their belief's mean moved on at its velocity comes closer than
/// cost.robot_radius + their radius (AgentRadius) + give_way_margin. With
/// `giving_way` (GoalChecker::Update passes its own) it goes on while they
/// walk towards it from closer than that plus the distance they walk in
/// twice give_way_time, whatever their heading: a noisy velocity would
/// otherwise stop and restart the give-way every period. False for
/// give_way_time 0 and for beliefs that are not finite.
bool PersonComing(const GoalCheckerParams& params, const CostParams& cost,
                  const Eigen::Vector2d& robot, const std::vector<AgentBelief>& beliefs,
                  bool giving_way = false);

class GoalChecker {
 public:
  /// Throws std::invalid_argument on invalid parameters.
  explicit GoalChecker(const GoalCheckerParams& params);

  /// A new goal: nothing latched.
  void Reset() {
    xy_reached_ = false;
    reached_ = false;
    giving_way_ = false;
  }

  /// The state for the robot at `robot` [x, y, theta]. Once within
  /// xy_tolerance that part stays met (the robot may drift while turning);
  /// once reached, it stays reached until Reset. The heading is checked only
  /// where the goal has one, yaw_tolerance >= 0 and the robot can turn
  /// (unicycle): a single integrator keeps the heading it has.
  /// `person_coming` (PersonComing) unlatches a reached goal: kGivingWay,
  /// and once they are past the goal is checked again from the start
  /// (reached where the robot is still within xy_tolerance, else MPPI
  /// drives it back).
  GoalState Update(RobotKind kind, const Eigen::Vector3d& robot, const Goal& goal,
                   bool person_coming = false);
  /// The same, with `person_coming` from PersonComing on `people` (with this
  /// checker's parameters and hysteresis).
  GoalState Update(RobotKind kind, const Eigen::Vector3d& robot, const Goal& goal,
                   const CostParams& cost, const std::vector<AgentBelief>& people) {
    return Update(kind, robot, goal,
                  PersonComing(params_, cost, robot.head<2>(), people, giving_way_));
  }

  /// The in-place turn towards the goal's heading (unicycle u = (0, omega)),
  /// omega bounded by u_max; zero for a goal without heading.
  Eigen::Vector2d TurnCommand(const RobotParams& robot_params, const Eigen::Vector3d& robot,
                              const Goal& goal) const;

 private:
  GoalCheckerParams params_;
  bool xy_reached_{false};
  bool reached_{false};
  bool giving_way_{false};
};

/// a - b wrapped into [-pi, pi).
double AngleDifference(double a, double b);

}  // namespace sigmaplan
