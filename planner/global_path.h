// Following a global path (docs/ALGORITHM.md §4, "Following a global
// path"): the path a global planner made (nav_msgs/Path on `plan`, or the
// grid planner below when none is given), and what the local planner takes
// from it every period: the robot's progress along it, a local goal a
// lookahead distance further on, and the stretch of path up to that goal,
// which the rollouts' path-tracking cost measures the distance to (as the
// path-follow and path-align critics of Nav2's MPPI controller).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "predictor/agent_model.h"  // Circle
#include "predictor/distance_field.h"

namespace sigmaplan {

/// The most points of a local path (the request to the workers carries it).
inline constexpr int kMaxLocalPathPoints = 32;

struct PathFollowingParams {
  bool enabled{false};     ///< follow a global path (the grid planner's when none is given)
  double weight{1.0};      ///< gamma_p: cost per metre off the local path, every step, >= 0
  double lookahead{2.0};   ///< [m] > 0: the local goal this far along the path
  int local_points{8};     ///< points of the local path, 2..kMaxLocalPathPoints
  double resolution{0.1};  ///< [m] > 0: the grid planner's cells
  /// [m] >= 0: the grid planner keeps robot_radius + clearance from the
  /// obstacles where it can; nearer costs obstacle_slowness per metre.
  double clearance{0.1};
};

/// Throws std::invalid_argument naming the field.
void ValidatePathFollowingParams(const PathFollowingParams& params);

/// A path as a polyline, and the robot's progress along it.
class GlobalPath {
 public:
  /// At least one point, all finite; repeated consecutive points are
  /// dropped. Throws std::invalid_argument.
  explicit GlobalPath(std::vector<Eigen::Vector2d> points);

  /// Moves the progress to the path point nearest p within `window` metres
  /// ahead of it; never backwards (a robot pushed back keeps its local goal
  /// ahead, and a path that passes near itself is not skipped).
  void Advance(const Eigen::Vector2d& p, double window);

  /// The point `s` metres along the path (clamped to its ends).
  Eigen::Vector2d At(double s) const;

  /// `points` points evenly spaced from the progress to `lookahead` metres
  /// further (or the path's end): the local path; its last column is the
  /// local goal.
  Eigen::Matrix2Xd Local(double lookahead, int points) const;

  double length() const { return arc_.back(); }
  double progress() const { return progress_; }
  const std::vector<Eigen::Vector2d>& points() const { return points_; }
  const Eigen::Vector2d& end() const { return points_.back(); }

 private:
  std::vector<Eigen::Vector2d> points_;
  std::vector<double> arc_;  ///< arc length at each point
  double progress_{0.0};
};

/// The distance from a point to a polyline and the distance to go along it
/// from the nearest point, for the rollouts' inner loops in double or
/// float: the segments are set up once per iteration.
template <typename T>
class PolylineDistance {
 public:
  /// `path`: 2 x n, n >= 1 (one point: the distance to it).
  void Set(const Eigen::Matrix2Xd& path) {
    n_ = static_cast<int>(path.cols()) - 1;
    x0_ = static_cast<T>(path(0, 0));
    y0_ = static_cast<T>(path(1, 0));
    double rest = 0.0;  // along the path from the end of segment i to its end
    for (int i = n_ - 1; i >= 0; --i) {
      const double len = (path.col(i + 1) - path.col(i)).norm();
      ax_[i] = static_cast<T>(path(0, i));
      ay_[i] = static_cast<T>(path(1, i));
      dx_[i] = static_cast<T>(path(0, i + 1) - path(0, i));
      dy_[i] = static_cast<T>(path(1, i + 1) - path(1, i));
      inv_[i] = len > 0.0 ? static_cast<T>(1.0 / (len * len)) : T(0);
      len_[i] = static_cast<T>(len);
      rest_[i] = static_cast<T>(rest);
      rest += len;
    }
    length_ = static_cast<T>(rest);
  }

  /// The distance from (x, y) to the path.
  T operator()(T x, T y) const {
    T to_go;
    return Nearest(x, y, &to_go);
  }

  /// The same, and in *to_go the length of the path from its point nearest
  /// (x, y) to its end.
  T Nearest(T x, T y, T* to_go) const {
    T distance;
    NearestLanes(&x, &y, 1, &distance, to_go);
    return distance;
  }

  /// Nearest for `n` points at once; the loops run over the points, so that
  /// they vectorise (the rollouts' lanes).
  void NearestLanes(const T* __restrict x, const T* __restrict y, int n, T* __restrict distance,
                    T* __restrict to_go) const {
    for (int l = 0; l < n; ++l) {
      distance[l] = (x[l] - x0_) * (x[l] - x0_) + (y[l] - y0_) * (y[l] - y0_);
      to_go[l] = length_;
    }
    for (int i = 0; i < n_; ++i) {
      // Copied out of the members: the lane loop then vectorises.
      const T ax = ax_[i], ay = ay_[i], dx = dx_[i], dy = dy_[i], inv = inv_[i];
      const T rest = rest_[i], len = len_[i];
      for (int l = 0; l < n; ++l) {
        const T px = x[l] - ax, py = y[l] - ay;
        const T t = UnitClamp((px * dx + py * dy) * inv);
        const T ex = px - t * dx, ey = py - t * dy;
        const T d2 = ex * ex + ey * ey;
        const bool nearer = d2 < distance[l];
        to_go[l] = nearer ? rest + (T(1) - t) * len : to_go[l];
        distance[l] = nearer ? d2 : distance[l];
      }
    }
    for (int l = 0; l < n; ++l) distance[l] = std::sqrt(distance[l]);
  }

 private:
  /// v clamped to [0, 1], NaN to 0 (as fmin(fmax(v, 0), 1), but inline:
  /// fminf and fmaxf are calls without -ffinite-math-only).
  static T UnitClamp(T v) { return v > T(0) ? (v < T(1) ? v : T(1)) : T(0); }

  int n_{0};
  T x0_{0}, y0_{0}, length_{0};
  T ax_[kMaxLocalPathPoints], ay_[kMaxLocalPathPoints], dx_[kMaxLocalPathPoints],
      dy_[kMaxLocalPathPoints], inv_[kMaxLocalPathPoints], len_[kMaxLocalPathPoints],
      rest_[kMaxLocalPathPoints];
};

struct GridPathParams {
  double resolution{0.1};         ///< [m] > 0: cell size
  double robot_radius{0.0};       ///< [m] >= 0: a cell nearer an obstacle is blocked
  double inflation{0.1};          ///< [m] >= robot_radius: nearer costs obstacle_slowness per metre
  double obstacle_slowness{10.0}; ///< >= 1
  double margin{3.0};             ///< [m] > 0: the grid reaches this far past start, goal and obstacles
};

/// A path from start to goal around the obstacles and the map's walls: A*
/// on an 8-connected grid of cells (a diagonal step only between two free
/// orthogonal neighbours), then shortened by straight shortcuts that come
/// no nearer an obstacle than the grid path did. The first point is start,
/// the last goal. False with *error naming why: start or goal in an
/// obstacle (clearance below the robot's radius), no way through, a grid
/// larger than kMaxGoalFieldNodes, or bad parameters.
bool PlanGridPath(const Eigen::Vector2d& start, const Eigen::Vector2d& goal,
                  const std::vector<Circle>& obstacles, const DistanceField* map,
                  const GridPathParams& params, std::vector<Eigen::Vector2d>* path,
                  std::string* error);

/// What a planner does with a global path every period (the planner node
/// and the in-process episode alike): keeps the path, from elsewhere or
/// from PlanGridPath, advances along it and hands out the local path.
class PathFollower {
 public:
  /// `robot_radius`: the cost's; `map` may be null. Throws
  /// std::invalid_argument on invalid parameters.
  PathFollower(const PathFollowingParams& params, double robot_radius,
               std::vector<Circle> obstacles, const DistanceField* map);

  /// Follows `points` (a path from a global planner); throws
  /// std::invalid_argument for no point or a non-finite one.
  void SetPath(std::vector<Eigen::Vector2d> points);
  /// Follows PlanGridPath's path from start to goal; false (and no path)
  /// with *error as PlanGridPath's.
  bool PlanPath(const Eigen::Vector2d& start, const Eigen::Vector2d& goal, std::string* error);
  void Clear() { path_.reset(); }

  bool has_path() const { return path_.has_value(); }
  const GlobalPath& path() const { return *path_; }

  /// Advances along the path to `robot` and returns the local path (its
  /// last column the local goal); 2 x 0 without a path.
  Eigen::Matrix2Xd Update(const Eigen::Vector2d& robot);

 private:
  PathFollowingParams params_;
  GridPathParams grid_;
  std::vector<Circle> obstacles_;
  const DistanceField* map_;
  std::optional<GlobalPath> path_;
};

}  // namespace sigmaplan
