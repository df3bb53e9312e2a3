#include "planner/global_path.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>
#include <queue>
#include <stdexcept>
#include <utility>

#include "planner/goal_field.h"  // kMaxGoalFieldNodes

namespace sigmaplan {

void ValidatePathFollowingParams(const PathFollowingParams& p) {
  auto require = [](bool ok, const char* what) {
    if (!ok) throw std::invalid_argument(std::string("path_following.") + what);
  };
  require(std::isfinite(p.weight) && p.weight >= 0.0, "weight must be finite and >= 0");
  require(std::isfinite(p.lookahead) && p.lookahead > 0.0, "lookahead must be finite and > 0");
  require(p.local_points >= 2 && p.local_points <= kMaxLocalPathPoints,
          "local_points must be in [2, 32]");
  require(std::isfinite(p.resolution) && p.resolution > 0.0, "resolution must be finite and > 0");
  require(std::isfinite(p.clearance) && p.clearance >= 0.0, "clearance must be finite and >= 0");
}

GlobalPath::GlobalPath(std::vector<Eigen::Vector2d> points) {
  if (points.empty()) throw std::invalid_argument("global path: no points");
  for (const Eigen::Vector2d& p : points) {
    if (!p.allFinite()) throw std::invalid_argument("global path: a point is not finite");
    if (points_.empty() || p != points_.back()) points_.push_back(p);
  }
  arc_.push_back(0.0);
  for (std::size_t i = 1; i < points_.size(); ++i) {
    arc_.push_back(arc_.back() + (points_[i] - points_[i - 1]).norm());
  }
}

void GlobalPath::Advance(const Eigen::Vector2d& p, double window) {
  const double until = progress_ + window;
  double best_d2 = (At(progress_) - p).squaredNorm(), best_s = progress_;
  for (std::size_t i = 0; i + 1 < points_.size(); ++i) {
    if (arc_[i + 1] < progress_) continue;
    if (arc_[i] > until) break;
    const Eigen::Vector2d a = points_[i], d = points_[i + 1] - a;
    const double len = arc_[i + 1] - arc_[i];
    // The nearest point of the segment's part inside [progress, until].
    const double lo = std::max(0.0, progress_ - arc_[i]), hi = std::min(len, until - arc_[i]);
    const double t = std::clamp((p - a).dot(d) / len, lo, hi);
    const double d2 = (a + d * (t / len) - p).squaredNorm();
    if (d2 < best_d2) {
      best_d2 = d2;
      best_s = arc_[i] + t;
    }
  }
  progress_ = std::max(progress_, best_s);
}

Eigen::Vector2d GlobalPath::At(double s) const {
  if (s <= 0.0) return points_.front();
  if (s >= length()) return points_.back();
  const std::size_t i = static_cast<std::size_t>(
      std::upper_bound(arc_.begin(), arc_.end(), s) - arc_.begin() - 1);
  const double t = (s - arc_[i]) / (arc_[i + 1] - arc_[i]);
  return points_[i] + t * (points_[i + 1] - points_[i]);
}

Eigen::Matrix2Xd GlobalPath::Local(double lookahead, int points) const {
  const double end = std::min(progress_ + lookahead, length());
  Eigen::Matrix2Xd local(2, points);
  for (int k = 0; k < points; ++k) {
    local.col(k) = At(progress_ + (end - progress_) * k / (points - 1));
  }
  return local;
}

namespace {

std::string Show(const Eigen::Vector2d& p) {
  char s[64];
  std::snprintf(s, sizeof s, "(%.3f, %.3f)", p.x(), p.y());
  return s;
}

double Clearance(const std::vector<Circle>& obstacles, const DistanceField* map,
                 const Eigen::Vector2d& p) {
  double c = std::numeric_limits<double>::infinity();
  for (const Circle& o : obstacles) c = std::min(c, (p - o.center).norm() - o.radius);
  if (map != nullptr) c = std::min(c, map->Distance(p));
  return c;
}

}  // namespace

bool PlanGridPath(const Eigen::Vector2d& start, const Eigen::Vector2d& goal,
                  const std::vector<Circle>& obstacles, const DistanceField* map,
                  const GridPathParams& params, std::vector<Eigen::Vector2d>* path,
                  std::string* error) {
  path->clear();
  const GridPathParams& q = params;
  if (!(q.resolution > 0.0) || !(q.robot_radius >= 0.0) || !(q.inflation >= q.robot_radius) ||
      !(q.obstacle_slowness >= 1.0) || !(q.margin > 0.0) || !std::isfinite(q.inflation) ||
      !std::isfinite(q.margin)) {
    *error = "grid path: invalid parameters";
    return false;
  }
  if (!start.allFinite() || !goal.allFinite()) {
    *error = "grid path: start or goal is not finite";
    return false;
  }
  for (const auto& [what, p] : {std::pair{"start", start}, std::pair{"goal", goal}}) {
    const double c = Clearance(obstacles, map, p);
    if (c < q.robot_radius) {
      *error = std::string("grid path: the ") + what + " " + Show(p) +
               " is in an obstacle (clearance " + std::to_string(c) + " m < the robot's radius " +
               std::to_string(q.robot_radius) + " m)";
      return false;
    }
  }
  // The grid: start, goal, the obstacles and the map, plus the margin.
  Eigen::Vector2d lo = start.cwiseMin(goal), hi = start.cwiseMax(goal);
  for (const Circle& o : obstacles) {
    lo = lo.cwiseMin((o.center.array() - o.radius).matrix());
    hi = hi.cwiseMax((o.center.array() + o.radius).matrix());
  }
  if (map != nullptr) {
    lo = lo.cwiseMin(map->lo());
    hi = hi.cwiseMax(map->hi());
  }
  lo.array() -= q.margin;
  hi.array() += q.margin;
  const double cells_x = std::ceil((hi.x() - lo.x()) / q.resolution);
  const double cells_y = std::ceil((hi.y() - lo.y()) / q.resolution);
  if (cells_x * cells_y > static_cast<double>(kMaxGoalFieldNodes)) {
    *error = "grid path: " + std::to_string(cells_x * cells_y) + " cells is beyond " +
             std::to_string(kMaxGoalFieldNodes) + " (start or goal far from the rest?)";
    return false;
  }
  const int nx = static_cast<int>(cells_x), ny = static_cast<int>(cells_y);
  auto centre = [&](int i, int j) {
    return Eigen::Vector2d(lo.x() + (i + 0.5) * q.resolution, lo.y() + (j + 0.5) * q.resolution);
  };
  auto cell_of = [&](const Eigen::Vector2d& p) {
    const int i = std::clamp(static_cast<int>((p.x() - lo.x()) / q.resolution), 0, nx - 1);
    const int j = std::clamp(static_cast<int>((p.y() - lo.y()) / q.resolution), 0, ny - 1);
    return j * nx + i;
  };
  // Cost per metre of each cell: 1 free, obstacle_slowness within the
  // inflation, infinite within the robot's radius (start and goal cells,
  // checked above, are never blocked).
  const std::size_t n = static_cast<std::size_t>(nx) * ny;
  std::vector<float> slowness(n);
  for (int j = 0; j < ny; ++j) {
    for (int i = 0; i < nx; ++i) {
      const double c = Clearance(obstacles, map, centre(i, j));
      slowness[static_cast<std::size_t>(j) * nx + i] =
          c < q.robot_radius ? std::numeric_limits<float>::infinity()
          : c < q.inflation  ? static_cast<float>(q.obstacle_slowness)
                             : 1.0f;
    }
  }
  const int s0 = cell_of(start), g0 = cell_of(goal);
  slowness[s0] = std::min(slowness[s0], static_cast<float>(q.obstacle_slowness));
  slowness[g0] = std::min(slowness[g0], static_cast<float>(q.obstacle_slowness));

  // A* with the octile distance (a lower bound: no cell costs under 1/m).
  const int gi = g0 % nx, gj = g0 / nx;
  auto heuristic = [&](int c) {
    const double dx = std::abs(c % nx - gi), dy = std::abs(c / nx - gj);
    return q.resolution * (std::max(dx, dy) + (std::sqrt(2.0) - 1.0) * std::min(dx, dy));
  };
  std::vector<double> cost(n, std::numeric_limits<double>::infinity());
  std::vector<int> parent(n, -1);
  std::vector<char> closed(n, 0);
  using Entry = std::pair<double, int>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<>> open;
  cost[s0] = 0.0;
  open.push({heuristic(s0), s0});
  while (!open.empty()) {
    const int c = open.top().second;
    open.pop();
    if (closed[c]) continue;
    closed[c] = 1;
    if (c == g0) break;
    const int ci = c % nx, cj = c / nx;
    for (int dj = -1; dj <= 1; ++dj) {
      for (int di = -1; di <= 1; ++di) {
        const int i = ci + di, j = cj + dj;
        if ((di == 0 && dj == 0) || i < 0 || j < 0 || i >= nx || j >= ny) continue;
        const int m = j * nx + i;
        if (closed[m] || !std::isfinite(slowness[m])) continue;
        if (di != 0 && dj != 0 &&
            (!std::isfinite(slowness[cj * nx + i]) || !std::isfinite(slowness[j * nx + ci]))) {
          continue;  // no corner cutting
        }
        const double step = q.resolution * (di != 0 && dj != 0 ? std::sqrt(2.0) : 1.0);
        const double g = cost[c] + step * 0.5 * (slowness[c] + slowness[m]);
        if (g < cost[m]) {
          cost[m] = g;
          parent[m] = c;
          open.push({g + heuristic(m), m});
        }
      }
    }
  }
  if (!closed[g0]) {
    *error = "grid path: no way from " + Show(start) + " to " + Show(goal) +
             " keeps the robot's radius from the obstacles";
    return false;
  }
  std::vector<Eigen::Vector2d> cells;
  for (int c = g0; c != -1; c = parent[c]) cells.push_back(centre(c % nx, c / nx));
  std::reverse(cells.begin(), cells.end());
  cells.front() = start;
  cells.back() = goal;

  // Shortcuts: from each kept point, on along the grid path as far as a
  // straight line that keeps at least the clearance the grid path had
  // between them (capped at the inflation).
  std::vector<double> clearance(cells.size());
  for (std::size_t k = 0; k < cells.size(); ++k) {
    clearance[k] = std::min(Clearance(obstacles, map, cells[k]), q.inflation);
  }
  auto line_keeps = [&](std::size_t a, std::size_t b) {
    const double need = *std::min_element(clearance.begin() + a, clearance.begin() + b + 1);
    const double len = (cells[b] - cells[a]).norm();
    const int samples = static_cast<int>(std::ceil(len / (0.5 * q.resolution)));
    for (int s = 1; s < samples; ++s) {
      const Eigen::Vector2d p = cells[a] + (cells[b] - cells[a]) * (double(s) / samples);
      if (Clearance(obstacles, map, p) < need - 1e-9) return false;
    }
    return true;
  };
  path->push_back(cells.front());
  std::size_t a = 0;
  while (a + 1 < cells.size()) {
    std::size_t b = a + 1;
    while (b + 1 < cells.size() && line_keeps(a, b + 1)) ++b;
    path->push_back(cells[b]);
    a = b;
  }
  return true;
}

PathFollower::PathFollower(const PathFollowingParams& params, double robot_radius,
                           std::vector<Circle> obstacles, const DistanceField* map)
    : params_(params), obstacles_(std::move(obstacles)), map_(map) {
  ValidatePathFollowingParams(params_);
  grid_.resolution = params_.resolution;
  grid_.robot_radius = robot_radius;
  grid_.inflation = robot_radius + params_.clearance;
}

void PathFollower::SetPath(std::vector<Eigen::Vector2d> points) { path_.emplace(std::move(points)); }

bool PathFollower::PlanPath(const Eigen::Vector2d& start, const Eigen::Vector2d& goal,
                            std::string* error) {
  path_.reset();
  std::vector<Eigen::Vector2d> points;
  if (!PlanGridPath(start, goal, obstacles_, map_, grid_, &points, error)) return false;
  path_.emplace(std::move(points));
  return true;
}

Eigen::Matrix2Xd PathFollower::Update(const Eigen::Vector2d& robot) {
  if (!path_) return Eigen::Matrix2Xd(2, 0);
  // The window: far enough for a robot that outran its local goal, short
  // enough not to jump to a later pass of a path that comes back near.
  path_->Advance(robot, 2.0 * params_.lookahead);
  return path_->Local(params_.lookahead, params_.local_points);
}

}  // namespace sigmaplan
