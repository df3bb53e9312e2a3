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

#include <vector>

#include <Eigen/Core>

#include "predictor/distance_field.h"
#include "predictor/node_grid.h"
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
  /// `map` (may be null): its walls, inflated the same, are obstacles too,
  /// and the grid covers it.
  GoalField(const Eigen::Vector2d& goal, const std::vector<Circle>& obstacles,
            const GoalFieldParams& params, const DistanceField* map = nullptr);

  /// The nodes the grid for these would have (may exceed kMaxGoalFieldNodes;
  /// +inf for non-finite input).
  static double Nodes(const Eigen::Vector2d& goal, const std::vector<Circle>& obstacles,
                      const GoalFieldParams& params, const DistanceField* map = nullptr);

  /// Geodesic distance from p to the goal [m].
  double Distance(const Eigen::Vector2d& p) const { return Lookup<double>(p.x(), p.y()); }

  /// The same in T (float lanes read a float copy of the grid).
  template <typename T>
  T Lookup(T x, T y) const {
    return grid_.Lookup<T>(x, y);
  }
  /// Lookup of N points at once (the batched rollouts' lanes), vectorised.
  template <typename T, int N>
  void LookupLanes(const T* x, const T* y, T* distance) const {
    grid_.LookupLanes<T>(x, y, distance, N);
  }

  const Eigen::Vector2d& goal() const { return goal_; }
  int nx() const { return grid_.nx(); }
  int ny() const { return grid_.ny(); }

 private:
  Eigen::Vector2d goal_;
  NodeGrid grid_;  ///< the distance at every node
};

}  // namespace sigmaplan
