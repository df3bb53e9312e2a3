#include "planner/goal_checker.h"

#include <algorithm>
#include <cmath>

#include "predictor/param_check.h"

namespace sigmaplan {

void ValidateGoalCheckerParams(const GoalCheckerParams& p) {
  RequireParam(std::isfinite(p.xy_tolerance) && p.xy_tolerance > 0.0, "goal_tolerance", "> 0",
               p.xy_tolerance);
  RequireParam(std::isfinite(p.yaw_tolerance) &&
                   (p.yaw_tolerance < 0.0 || (p.yaw_tolerance > 0.0 && p.yaw_tolerance <= M_PI)),
               "goal_yaw_tolerance", "in (0, pi] or negative (not checked)", p.yaw_tolerance);
  RequireParam(std::isfinite(p.rotate_gain) && p.rotate_gain > 0.0, "goal_rotate_gain", "> 0",
               p.rotate_gain);
  RequireParam(std::isfinite(p.give_way_time) && p.give_way_time >= 0.0, "goal_give_way_time",
               ">= 0", p.give_way_time);
  RequireParam(std::isfinite(p.give_way_margin) && p.give_way_margin >= 0.0,
               "goal_give_way_margin", ">= 0", p.give_way_margin);
}

GoalChecker::GoalChecker(const GoalCheckerParams& params) : params_(params) {
  ValidateGoalCheckerParams(params_);
}

double AngleDifference(double a, double b) {
  double d = std::fmod(a - b + M_PI, 2.0 * M_PI);
  if (d < 0.0) d += 2.0 * M_PI;
  return d - M_PI;
}

GoalState GoalChecker::Update(RobotKind kind, const Eigen::Vector3d& robot, const Goal& goal,
                              bool person_coming) {
  if (person_coming && (reached_ || giving_way_)) {
    giving_way_ = true;
    reached_ = false;
    xy_reached_ = false;
    return GoalState::kGivingWay;
  }
  giving_way_ = false;
  if (reached_) return GoalState::kReached;
  if (!xy_reached_) {
    xy_reached_ = (robot.head<2>() - goal.position).norm() <= params_.xy_tolerance;
    if (!xy_reached_) return GoalState::kApproaching;
  }
  const bool check_yaw =
      goal.yaw.has_value() && params_.yaw_tolerance >= 0.0 && kind == RobotKind::kUnicycle;
  if (check_yaw && std::abs(AngleDifference(*goal.yaw, robot.z())) > params_.yaw_tolerance) {
    return GoalState::kTurning;
  }
  reached_ = true;
  return GoalState::kReached;
}

Eigen::Vector2d GoalChecker::TurnCommand(const RobotParams& robot_params,
                                         const Eigen::Vector3d& robot, const Goal& goal) const {
  if (!goal.yaw) return Eigen::Vector2d::Zero();
  const double omega = params_.rotate_gain * AngleDifference(*goal.yaw, robot.z());
  const double bound = robot_params.u_max.y();
  return {0.0, std::max(-bound, std::min(bound, omega))};
}

bool PersonComing(const GoalCheckerParams& params, const CostParams& cost,
                  const Eigen::Vector2d& robot, const std::vector<AgentBelief>& beliefs,
                  bool giving_way) {
  if (params.give_way_time <= 0.0) return false;
  for (const AgentBelief& b : beliefs) {
    if (!b.mean.allFinite() || !b.velocity.allFinite()) continue;
    const double speed2 = b.velocity.squaredNorm();
    if (speed2 < kGiveWayMinSpeed * kGiveWayMinSpeed) continue;  // standing
    const Eigen::Vector2d offset = b.mean - robot;
    const double along = offset.dot(b.velocity);
    if (along >= 0.0) continue;  // walking away, or past already
    const double reach = cost.robot_radius + AgentRadius(cost, b) + params.give_way_margin;
    if (giving_way) {
      // Still coming towards the robot and near enough to reach it within
      // twice give_way_time, whatever their heading's noise.
      if (offset.norm() < reach + 2.0 * std::sqrt(speed2) * params.give_way_time) return true;
      continue;
    }
    // The closest approach of mean + t velocity, t in [0, give_way_time].
    const double t = std::min(-along / speed2, params.give_way_time);
    if ((offset + t * b.velocity).norm() < reach) return true;
  }
  return false;
}

}  // namespace sigmaplan
