// The distance to the nearest occupied cell of an occupancy grid (a map of
// walls), for the robot's obstacle cost, the people's obstacle field and the
// geodesic goal on a map.
// Computed once per map by the exact Euclidean distance transform of
// Felzenszwalb and Huttenlocher (2012) and looked up with bilinear
// interpolation at the cells' centres (NodeGrid).
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "predictor/node_grid.h"

namespace sigmaplan {

/// An occupancy grid as nav_msgs/OccupancyGrid holds it: cell (i, j) (column
/// i along x, row j along y, from the origin) at cells[j * width + i], 0 free
/// to 100 occupied, -1 unknown. No rotation of the origin.
struct OccupancyGrid {
  double resolution{0.05};                          ///< [m] per cell, > 0
  Eigen::Vector2d origin{Eigen::Vector2d::Zero()};  ///< [m] corner of cell (0, 0)
  int width{0};                                     ///< cells along x, >= 2
  int height{0};                                    ///< cells along y, >= 2
  std::vector<std::int8_t> cells;
};

/// Maps larger than this many cells are refused.
inline constexpr long kMaxMapCells = 64'000'000;

class DistanceField {
 public:
  /// A cell is an obstacle when its value is >= occupied_threshold, or when
  /// it is unknown (-1) and unknown_is_occupied. Throws std::invalid_argument
  /// for a grid of the wrong size or shape.
  explicit DistanceField(const OccupancyGrid& grid, int occupied_threshold = 50,
                         bool unknown_is_occupied = true);

  /// [m] from p to the nearest obstacle's boundary: the distance between
  /// cell centres less half a cell, -resolution/2 inside an obstacle cell,
  /// interpolated (so 0 on the boundary between a free and an obstacle
  /// cell). With no obstacle cell, the grid's diagonal everywhere.
  double Distance(const Eigen::Vector2d& p) const { return Lookup<double>(p.x(), p.y()); }

  template <typename T>
  T Lookup(T x, T y) const {
    return grid_.Lookup<T>(x, y);
  }

  /// The distance at (x, y) and the direction away from the nearest wall:
  /// the gradient of the interpolated distance (not normalised; zero where
  /// the field is flat), from the same cell as the distance: the people's
  /// obstacle field.
  template <typename T>
  void Away(T x, T y, T* distance, T* gx, T* gy) const {
    *distance = grid_.LookupWithGradient<T>(x, y, gx, gy);
  }

  /// Lookup of N points at once (the batched rollouts' lanes), vectorised.
  template <typename T, int N>
  void LookupLanes(const T* x, const T* y, T* distance) const {
    grid_.LookupLanes<T>(x, y, distance, N);
  }
  /// Away of N points at once, vectorised.
  template <typename T, int N>
  void AwayLanes(const T* x, const T* y, T* distance, T* gx, T* gy) const {
    grid_.LookupWithGradientLanes<T>(x, y, distance, gx, gy, N);
  }

  /// Whether the cell holding p is an obstacle (false outside the grid).
  bool Occupied(const Eigen::Vector2d& p) const;
  /// [m] the box the grid covers: lower-left and upper-right corner.
  Eigen::Vector2d lo() const { return origin_; }
  Eigen::Vector2d hi() const;
  double resolution() const { return resolution_; }

 private:
  Eigen::Vector2d origin_;
  double resolution_;
  int width_, height_;
  std::vector<char> obstacle_;  ///< per cell
  NodeGrid grid_;               ///< at the cells' centres
};

/// Squared distance transform of one line (Felzenszwalb & Huttenlocher): d[q]
/// = min_p (q - p)² + f[p], for f's n values (0 at sources, +inf elsewhere).
void SquaredDistance1d(const double* f, int n, double* d);

}  // namespace sigmaplan
