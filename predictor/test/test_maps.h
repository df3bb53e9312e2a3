// Occupancy grids for the tests of the map code.
#pragma once

#include <cstddef>

#include <Eigen/Core>

#include "predictor/distance_field.h"

namespace sigmaplan::testing {

/// A width x height grid of free cells of `resolution` from `origin`.
inline OccupancyGrid FreeGrid(double resolution, const Eigen::Vector2d& origin, int width,
                              int height) {
  OccupancyGrid g;
  g.resolution = resolution;
  g.origin = origin;
  g.width = width;
  g.height = height;
  g.cells.assign(static_cast<std::size_t>(width) * static_cast<std::size_t>(height), 0);
  return g;
}

}  // namespace sigmaplan::testing
