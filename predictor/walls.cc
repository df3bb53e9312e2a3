#include "predictor/walls.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace sigmaplan {
namespace {

/// [m] from p to the segment a-b.
double SegmentDistance(const Eigen::Vector2d& p, const Eigen::Vector2d& a,
                       const Eigen::Vector2d& b) {
  const Eigen::Vector2d ab = b - a;
  const double length2 = ab.squaredNorm();
  const double t = length2 > 0.0 ? std::clamp((p - a).dot(ab) / length2, 0.0, 1.0) : 0.0;
  return (p - (a + t * ab)).norm();
}

/// The segments of a wall: consecutive points, and last to first if closed.
template <class F>
void ForEachSegment(const Wall& wall, F f) {
  const std::size_t n = wall.points.size();
  for (std::size_t k = 0; k + 1 < n; ++k) f(wall.points[k], wall.points[k + 1]);
  if (wall.closed && n > 2) f(wall.points[n - 1], wall.points[0]);
}

/// Even-odd rule: whether p is inside the polygon through `points`.
bool Inside(const Eigen::Vector2d& p, const std::vector<Eigen::Vector2d>& points) {
  bool inside = false;
  for (std::size_t k = 0, l = points.size() - 1; k < points.size(); l = k++) {
    const Eigen::Vector2d& a = points[k];
    const Eigen::Vector2d& b = points[l];
    if ((a.y() > p.y()) != (b.y() > p.y()) &&
        p.x() < (b.x() - a.x()) * (p.y() - a.y()) / (b.y() - a.y()) + a.x()) {
      inside = !inside;
    }
  }
  return inside;
}

}  // namespace

OccupancyGrid GridAround(const std::vector<Wall>& walls, double resolution, double margin) {
  if (!(std::isfinite(resolution) && resolution > 0.0) || !(std::isfinite(margin) && margin >= 0)) {
    throw std::invalid_argument("walls: resolution must be > 0 and the margin >= 0");
  }
  Eigen::Vector2d lo = Eigen::Vector2d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector2d hi = -lo;
  for (const Wall& wall : walls) {
    for (const Eigen::Vector2d& p : wall.points) {
      if (!p.allFinite()) throw std::invalid_argument("walls: a point is not finite");
      lo = lo.cwiseMin(p - Eigen::Vector2d::Constant(margin + 0.5 * wall.thickness));
      hi = hi.cwiseMax(p + Eigen::Vector2d::Constant(margin + 0.5 * wall.thickness));
    }
  }
  if (!(lo.x() <= hi.x())) throw std::invalid_argument("walls: no points");
  const double width = std::ceil((hi.x() - lo.x()) / resolution) + 1.0;
  const double height = std::ceil((hi.y() - lo.y()) / resolution) + 1.0;
  if (width * height > static_cast<double>(kMaxMapCells)) {
    throw std::invalid_argument("walls: they span " + std::to_string(hi.x() - lo.x()) + " x " +
                                std::to_string(hi.y() - lo.y()) + " m, more than " +
                                std::to_string(kMaxMapCells) + " cells of " +
                                std::to_string(resolution) + " m");
  }
  OccupancyGrid grid;
  grid.resolution = resolution;
  grid.origin = lo;
  grid.width = static_cast<int>(width);
  grid.height = static_cast<int>(height);
  grid.cells.assign(static_cast<std::size_t>(grid.width) * grid.height, 0);
  return grid;
}

void DrawWalls(const std::vector<Wall>& walls, OccupancyGrid* grid) {
  const double h = grid->resolution;
  auto centre = [&](int i, int j) {
    return Eigen::Vector2d(grid->origin.x() + (i + 0.5) * h, grid->origin.y() + (j + 0.5) * h);
  };
  auto mark = [&](int i, int j) {
    grid->cells[static_cast<std::size_t>(j) * grid->width + i] = 100;
  };
  // The cell range [i0, i1] x [j0, j1] covering the box lo-hi, clipped.
  auto range = [&](const Eigen::Vector2d& lo, const Eigen::Vector2d& hi, int* i0, int* i1, int* j0,
                   int* j1) {
    auto cell = [&](double v, double o, int n) {
      return static_cast<int>(std::clamp(std::floor((v - o) / h), -1.0, static_cast<double>(n)));
    };
    *i0 = std::max(cell(lo.x(), grid->origin.x(), grid->width), 0);
    *j0 = std::max(cell(lo.y(), grid->origin.y(), grid->height), 0);
    *i1 = std::min(cell(hi.x(), grid->origin.x(), grid->width), grid->width - 1);
    *j1 = std::min(cell(hi.y(), grid->origin.y(), grid->height), grid->height - 1);
  };
  for (const Wall& wall : walls) {
    // (and a little more: a point of the line on a cell's corner is exactly
    // half a diagonal from the centre)
    const double reach = std::max(0.5 * wall.thickness, h / std::sqrt(2.0)) * (1.0 + 1e-9);
    ForEachSegment(wall, [&](const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
      int i0, i1, j0, j1;
      range(a.cwiseMin(b).array() - reach, a.cwiseMax(b).array() + reach, &i0, &i1, &j0, &j1);
      for (int j = j0; j <= j1; ++j) {
        for (int i = i0; i <= i1; ++i) {
          if (SegmentDistance(centre(i, j), a, b) <= reach) mark(i, j);
        }
      }
    });
    if (wall.closed && wall.points.size() > 2) {
      Eigen::Vector2d lo = wall.points[0], hi = wall.points[0];
      for (const Eigen::Vector2d& p : wall.points) {
        lo = lo.cwiseMin(p);
        hi = hi.cwiseMax(p);
      }
      int i0, i1, j0, j1;
      range(lo, hi, &i0, &i1, &j0, &j1);
      for (int j = j0; j <= j1; ++j) {
        for (int i = i0; i <= i1; ++i) {
          if (Inside(centre(i, j), wall.points)) mark(i, j);
        }
      }
    }
  }
}

}  // namespace sigmaplan
