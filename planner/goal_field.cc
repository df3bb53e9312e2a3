#include "planner/goal_field.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <queue>
#include <stdexcept>
#include <string>
#include <utility>

namespace sigmaplan {
namespace {

void Require(bool ok, const std::string& what) {
  if (!ok) throw std::invalid_argument("goal field: " + what);
}

// The upwind update of the eikonal equation |grad T| = s at node (i, j)
// from its accepted neighbours (value(i, j) = inf for the others): along
// each axis the smaller side, second order where the node beyond it is
// accepted and not larger (Sethian's second-order scheme), else first order.
template <typename ValueAt>
double Update(const ValueAt& value, int i, int j, double s, double h) {
  struct Term {
    double c2;  // squared coefficient of (T - a)
    double a;   // the upwind estimate
  };
  Term terms[2];
  int n = 0;
  for (int axis = 0; axis < 2; ++axis) {
    Term best{0.0, std::numeric_limits<double>::infinity()};
    for (int side : {-1, 1}) {
      const int di = axis == 0 ? side : 0, dj = axis == 1 ? side : 0;
      const double t1 = value(i + di, j + dj);
      if (!(t1 < best.a)) continue;
      const double t2 = value(i + 2 * di, j + 2 * dj);
      best = t2 <= t1 ? Term{2.25 / (h * h), (4.0 * t1 - t2) / 3.0} : Term{1.0 / (h * h), t1};
    }
    if (std::isfinite(best.a)) terms[n++] = best;
  }
  if (n == 2 && terms[1].a < terms[0].a) std::swap(terms[0], terms[1]);
  if (n == 2) {
    // sum_d c2_d (T - a_d)² = s²: the larger root, valid if upwind of both.
    const double alpha = terms[0].c2 + terms[1].c2;
    const double beta = -2.0 * (terms[0].c2 * terms[0].a + terms[1].c2 * terms[1].a);
    const double gamma =
        terms[0].c2 * terms[0].a * terms[0].a + terms[1].c2 * terms[1].a * terms[1].a - s * s;
    const double disc = beta * beta - 4.0 * alpha * gamma;
    if (disc >= 0.0) {
      const double t = (-beta + std::sqrt(disc)) / (2.0 * alpha);
      if (t >= terms[1].a) return t;
    }
  }
  return terms[0].a + s / std::sqrt(terms[0].c2);
}

// The grid's box: the goal and the inflated obstacles, plus the margin.
void GridBox(const Eigen::Vector2d& goal, const std::vector<Circle>& obstacles,
             const GoalFieldParams& params, const DistanceField* map, Eigen::Vector2d* lo,
             Eigen::Vector2d* hi) {
  *lo = goal;
  *hi = goal;
  if (map != nullptr) {
    *lo = lo->cwiseMin(map->lo());
    *hi = hi->cwiseMax(map->hi());
  }
  for (const Circle& c : obstacles) {
    const double r = c.radius + params.inflation;
    *lo = lo->cwiseMin(c.center - Eigen::Vector2d::Constant(r));
    *hi = hi->cwiseMax(c.center + Eigen::Vector2d::Constant(r));
  }
  *lo -= Eigen::Vector2d::Constant(params.margin);
  *hi += Eigen::Vector2d::Constant(params.margin);
}

}  // namespace

double GoalField::Nodes(const Eigen::Vector2d& goal, const std::vector<Circle>& obstacles,
                        const GoalFieldParams& params, const DistanceField* map) {
  Eigen::Vector2d lo, hi;
  GridBox(goal, obstacles, params, map, &lo, &hi);
  const double nodes = (std::ceil((hi.x() - lo.x()) / params.resolution) + 1.0) *
                       (std::ceil((hi.y() - lo.y()) / params.resolution) + 1.0);
  return std::isfinite(nodes) ? nodes : std::numeric_limits<double>::infinity();
}

GoalField::GoalField(const Eigen::Vector2d& goal, const std::vector<Circle>& obstacles,
                     const GoalFieldParams& params, const DistanceField* map)
    : goal_(goal) {
  const double h = params.resolution;
  Require(goal.allFinite(), "the goal is not finite");
  Require(std::isfinite(params.resolution) && params.resolution > 0.0,
          "resolution must be > 0, got " + std::to_string(params.resolution));
  Require(std::isfinite(params.inflation) && params.inflation >= 0.0,
          "inflation must be >= 0, got " + std::to_string(params.inflation));
  Require(std::isfinite(params.margin) && params.margin > 0.0,
          "margin must be > 0, got " + std::to_string(params.margin));
  Require(std::isfinite(params.obstacle_slowness) && params.obstacle_slowness >= 1.0,
          "obstacle_slowness must be >= 1, got " + std::to_string(params.obstacle_slowness));

  Eigen::Vector2d lo, hi;
  GridBox(goal, obstacles, params, map, &lo, &hi);
  const double cells_x = std::ceil((hi.x() - lo.x()) / h);
  const double cells_y = std::ceil((hi.y() - lo.y()) / h);
  Require(std::isfinite(cells_x) && std::isfinite(cells_y) &&
              (cells_x + 1.0) * (cells_y + 1.0) <= static_cast<double>(kMaxGoalFieldNodes),
          "a grid of " + std::to_string(cells_x + 1.0) + " x " + std::to_string(cells_y + 1.0) +
              " nodes is beyond " + std::to_string(kMaxGoalFieldNodes) +
              " (resolution too fine for the obstacles' extent?)");
  const int nx = static_cast<int>(cells_x) + 1;
  const int ny = static_cast<int>(cells_y) + 1;
  const double x0 = lo.x();
  const double y0 = lo.y();
  const auto nodes = static_cast<std::size_t>(nx) * static_cast<std::size_t>(ny);

  // Slowness of every node: 1 in free space, obstacle_slowness inside an
  // inflated obstacle (only the nodes of its bounding box are visited).
  std::vector<double> slowness(nodes, 1.0);
  for (const Circle& c : obstacles) {
    const double r = c.radius + params.inflation;
    const int i0 = std::max(0, static_cast<int>(std::floor((c.center.x() - r - x0) / h)));
    const int i1 = std::min(nx - 1, static_cast<int>(std::ceil((c.center.x() + r - x0) / h)));
    const int j0 = std::max(0, static_cast<int>(std::floor((c.center.y() - r - y0) / h)));
    const int j1 = std::min(ny - 1, static_cast<int>(std::ceil((c.center.y() + r - y0) / h)));
    for (int j = j0; j <= j1; ++j) {
      for (int i = i0; i <= i1; ++i) {
        const double dx = x0 + i * h - c.center.x(), dy = y0 + j * h - c.center.y();
        if (dx * dx + dy * dy < r * r) slowness[j * nx + i] = params.obstacle_slowness;
      }
    }
  }

  if (map != nullptr) {  // the map's walls, inflated alike
    for (int j = 0; j < ny; ++j) {
      for (int i = 0; i < nx; ++i) {
        if (map->Distance({x0 + i * h, y0 + j * h}) < params.inflation) {
          slowness[static_cast<std::size_t>(j) * nx + i] = params.obstacle_slowness;
        }
      }
    }
  }

  // Fast marching. Nodes within two cells of the goal start with their exact
  // (straight) distance: the upwind scheme is least accurate next to a point
  // source.
  constexpr double kInf = std::numeric_limits<double>::infinity();
  std::vector<double> value(nodes, kInf);
  std::vector<char> accepted(nodes, 0);
  using Entry = std::pair<double, std::size_t>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> trial;
  const int gi = static_cast<int>(std::lround((goal.x() - x0) / h));
  const int gj = static_cast<int>(std::lround((goal.y() - y0) / h));
  for (int j = std::max(0, gj - 2); j <= std::min(ny - 1, gj + 2); ++j) {
    for (int i = std::max(0, gi - 2); i <= std::min(nx - 1, gi + 2); ++i) {
      const std::size_t n = static_cast<std::size_t>(j) * nx + i;
      const Eigen::Vector2d p(x0 + i * h, y0 + j * h);
      value[n] = (p - goal).norm() * slowness[n];
      trial.push({value[n], n});
    }
  }
  auto value_at = [&](int i, int j) {
    if (i < 0 || j < 0 || i >= nx || j >= ny) return kInf;
    const std::size_t n = static_cast<std::size_t>(j) * nx + i;
    return accepted[n] ? value[n] : kInf;
  };
  while (!trial.empty()) {
    const auto [t, n] = trial.top();
    trial.pop();
    if (accepted[n] || t > value[n]) continue;  // stale entry
    accepted[n] = 1;
    const int i = static_cast<int>(n % nx), j = static_cast<int>(n / nx);
    const int di[4] = {1, -1, 0, 0}, dj[4] = {0, 0, 1, -1};
    for (int d = 0; d < 4; ++d) {
      const int ni = i + di[d], nj = j + dj[d];
      if (ni < 0 || nj < 0 || ni >= nx || nj >= ny) continue;
      const std::size_t m = static_cast<std::size_t>(nj) * nx + ni;
      if (accepted[m]) continue;
      const double candidate = Update(value_at, ni, nj, slowness[m], h);
      if (candidate < value[m]) {
        value[m] = candidate;
        trial.push({candidate, m});
      }
    }
  }
  grid_ = NodeGrid(x0, y0, h, nx, ny, std::move(value));
}

}  // namespace sigmaplan
