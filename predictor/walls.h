// Walls given as line segments and polygons, drawn into an occupancy grid so
// that the one distance field (predictor/distance_field.h) serves the
// robot's obstacle cost, the people's obstacle field, the geodesic goal and
// the metrics alike, with or without a map.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "predictor/distance_field.h"

namespace sigmaplan {

/// A wall: the polyline through `points` (>= 2), or with `closed` the
/// polygon they bound, filled. Its cells are those within thickness / 2 of
/// the line, and at least those the line crosses.
struct Wall {
  std::vector<Eigen::Vector2d> points;  ///< [m] world frame
  bool closed{false};
  double thickness{0.0};  ///< [m] >= 0
};

/// An empty grid of `resolution` covering every wall's points with `margin`
/// [m] around them. Throws std::invalid_argument if it would exceed
/// kMaxMapCells or a value is not finite.
OccupancyGrid GridAround(const std::vector<Wall>& walls, double resolution, double margin);

/// Marks the walls' cells occupied (100) in `grid`. A wall's cells are those
/// whose centre lies within max(thickness / 2, resolution / sqrt(2)) of its
/// line, so a line leaves no gap between cells; a closed wall also fills the
/// cells whose centre lies inside it (even-odd rule). Parts outside the
/// grid are left out. On the distance field the wall's boundary is so within
/// about one cell of thickness / 2 from its line.
void DrawWalls(const std::vector<Wall>& walls, OccupancyGrid* grid);

}  // namespace sigmaplan
