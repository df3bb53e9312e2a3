// The distance to the goal around the static obstacles (a navigation
// function), for the planner's goal cost (docs/ALGORITHM.md §4, "Goal
// cost"). With the straight-line distance a sampling planner that sees
// H dt seconds ahead stops in front of an obstacle between it and the goal,
// or in front of a gap too narrow for it, because every rollout that goes
// around first goes away from the goal. The geodesic distance has no such
// minimum: it is the length of the shortest path that keeps the robot
// (inflated by its radius and a clearance) out of every obstacle.
//
// Solved once per goal by the fast marching method (Sethian 1996, its
// second-order upwind update) on a grid of nodes; crossing an obstacle is allowed but costs
// `obstacle_slowness` metres per metre, so the field is finite and
// continuous everywhere (a robot that starts inside an inflated obstacle
// still has a way out). Looked up with bilinear interpolation; outside the
// grid, the value at the nearest grid point plus the straight distance to it.
// The field depends only on the goal, the obstacles and these parameters:
// every process that evaluates rollouts computes the same bits.
#pragma once

#include <algorithm>
#include <cmath>
#include <type_traits>
#include <vector>

#include <Eigen/Core>

#include "predictor/agent_model.h"  // Circle

namespace sigmaplan {

struct GoalFieldParams {
  double resolution{0.1};         ///< grid spacing [m], > 0
  double inflation{0.0};          ///< obstacles grown by this [m] (robot radius + clearance), >= 0
  double margin{6.0};             ///< the grid reaches this far past goal and obstacles [m], > 0
  double obstacle_slowness{10.0}; ///< cost of a metre inside an obstacle [m], >= 1
};

/// Grids larger than this many nodes are refused (a typo in the resolution).
inline constexpr long kMaxGoalFieldNodes = 16'000'000;

class GoalField {
 public:
  /// Throws std::invalid_argument on invalid parameters or a grid beyond
  /// kMaxGoalFieldNodes.
  GoalField(const Eigen::Vector2d& goal, const std::vector<Circle>& obstacles,
            const GoalFieldParams& params);

  /// The nodes the grid for these would have (may exceed kMaxGoalFieldNodes;
  /// +inf for non-finite input).
  static double Nodes(const Eigen::Vector2d& goal, const std::vector<Circle>& obstacles,
                      const GoalFieldParams& params);

  /// Geodesic distance from p to the goal [m].
  double Distance(const Eigen::Vector2d& p) const { return Lookup<double>(p.x(), p.y()); }

  /// The same in T (float lanes read a float copy of the grid). Inline: it
  /// runs in the rollouts' innermost loop.
  template <typename T>
  T Lookup(T x, T y) const {
    const T h = static_cast<T>(h_);
    const T x0 = static_cast<T>(x0_), y0 = static_cast<T>(y0_);
    const T x1 = x0 + h * static_cast<T>(nx_ - 1), y1 = y0 + h * static_cast<T>(ny_ - 1);
    // fmin/fmax rather than clamp: a NaN coordinate lands on the grid's edge
    // and the straight part keeps the NaN.
    const T cx = std::fmin(std::fmax(x, x0), x1), cy = std::fmin(std::fmax(y, y0), y1);
    const T outside = std::sqrt((x - cx) * (x - cx) + (y - cy) * (y - cy));
    const T fx = (cx - x0) / h, fy = (cy - y0) / h;
    const int i = std::min(static_cast<int>(fx), nx_ - 2);
    const int j = std::min(static_cast<int>(fy), ny_ - 2);
    const T tx = fx - static_cast<T>(i), ty = fy - static_cast<T>(j);
    const T* v = Values<T>() + static_cast<std::size_t>(j) * nx_ + i;
    const T bottom = v[0] + tx * (v[1] - v[0]);
    const T top = v[nx_] + tx * (v[nx_ + 1] - v[nx_]);
    return bottom + ty * (top - bottom) + outside;
  }

  const Eigen::Vector2d& goal() const { return goal_; }
  int nx() const { return nx_; }
  int ny() const { return ny_; }

 private:
  template <typename T>
  const T* Values() const {
    if constexpr (std::is_same_v<T, float>) {
      return value_f_.data();
    } else {
      return value_.data();
    }
  }

  Eigen::Vector2d goal_;
  double x0_{0.0}, y0_{0.0}, h_{0.1};
  int nx_{0}, ny_{0};
  std::vector<double> value_;   ///< node (i, j) at value_[j * nx_ + i]
  std::vector<float> value_f_;  ///< the same, rounded to float
};

}  // namespace sigmaplan
