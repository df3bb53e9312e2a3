// Robot kinematics: single integrator and unicycle. State [x, y, theta].
#pragma once

#include <cmath>

#include <Eigen/Core>

#include "planner/params.h"

namespace sigmaplan {

/// One explicit Euler step of the robot with control u (already bounded).
inline Eigen::Vector3d RobotStep(RobotKind kind, const Eigen::Vector3d& x,
                                 const Eigen::Vector2d& u, double dt) {
  if (kind == RobotKind::kSingleIntegrator) {
    return {x(0) + dt * u(0), x(1) + dt * u(1), x(2)};
  }
  // Unicycle: u = (v [m/s], omega [rad/s]).
  return {x(0) + dt * u(0) * std::cos(x(2)), x(1) + dt * u(0) * std::sin(x(2)),
          x(2) + dt * u(1)};
}

inline Eigen::Vector2d ClipControl(const RobotParams& robot, const Eigen::Vector2d& u) {
  return u.cwiseMax(-robot.u_max).cwiseMin(robot.u_max);
}

}  // namespace sigmaplan
