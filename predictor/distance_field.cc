#include "predictor/distance_field.h"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace sigmaplan {

void SquaredDistance1d(const double* f, int n, double* d) {
  // The lower envelope of the parabolas (q - p)² + f[p] rooted at v[0..k],
  // z[k..k+1] the range where parabola v[k] is lowest.
  constexpr double kInf = std::numeric_limits<double>::infinity();
  std::vector<int> v(n);
  std::vector<double> z(n + 1);
  int k = -1;
  for (int q = 0; q < n; ++q) {
    if (!std::isfinite(f[q])) continue;
    double s = -kInf;
    while (k >= 0) {
      const int p = v[k];
      s = ((f[q] + q * q) - (f[p] + p * p)) / (2.0 * (q - p));
      if (s > z[k]) break;
      --k;
    }
    ++k;
    v[k] = q;
    z[k] = k == 0 ? -kInf : s;
    z[k + 1] = kInf;
  }
  if (k < 0) {  // no source on the line
    for (int q = 0; q < n; ++q) d[q] = kInf;
    return;
  }
  int j = 0;
  for (int q = 0; q < n; ++q) {
    while (z[j + 1] < q) ++j;
    const double dq = q - v[j];
    d[q] = dq * dq + f[v[j]];
  }
}

DistanceField::DistanceField(const OccupancyGrid& grid, int occupied_threshold,
                             bool unknown_is_occupied)
    : origin_(grid.origin), resolution_(grid.resolution), width_(grid.width), height_(grid.height) {
  if (!(std::isfinite(grid.resolution) && grid.resolution > 0.0) || !grid.origin.allFinite()) {
    throw std::invalid_argument("map: resolution must be > 0 and the origin finite");
  }
  if (grid.width < 2 || grid.height < 2 ||
      static_cast<double>(grid.width) * grid.height > static_cast<double>(kMaxMapCells)) {
    throw std::invalid_argument("map: " + std::to_string(grid.width) + " x " +
                                std::to_string(grid.height) + " cells; expected 2 x 2 to " +
                                std::to_string(kMaxMapCells) + " cells");
  }
  const auto cells = static_cast<std::size_t>(width_) * static_cast<std::size_t>(height_);
  if (grid.cells.size() != cells) {
    throw std::invalid_argument("map: " + std::to_string(grid.cells.size()) + " cell values for " +
                                std::to_string(cells) + " cells");
  }
  constexpr double kInf = std::numeric_limits<double>::infinity();
  obstacle_.resize(cells);
  std::vector<double> squared(cells);
  bool any = false;
  for (std::size_t c = 0; c < cells; ++c) {
    const int v = grid.cells[c];
    obstacle_[c] = v >= occupied_threshold || (v < 0 && unknown_is_occupied);
    squared[c] = obstacle_[c] ? 0.0 : kInf;
    any = any || obstacle_[c];
  }
  // Columns, then rows: exact squared distances in cells.
  std::vector<double> in(std::max(width_, height_)), out(std::max(width_, height_));
  for (int i = 0; i < width_; ++i) {
    for (int j = 0; j < height_; ++j) in[j] = squared[static_cast<std::size_t>(j) * width_ + i];
    SquaredDistance1d(in.data(), height_, out.data());
    for (int j = 0; j < height_; ++j) squared[static_cast<std::size_t>(j) * width_ + i] = out[j];
  }
  for (int j = 0; j < height_; ++j) {
    double* row = &squared[static_cast<std::size_t>(j) * width_];
    SquaredDistance1d(row, width_, out.data());
    std::copy(out.begin(), out.begin() + width_, row);
  }
  const double far = std::hypot(width_, height_) * resolution_;
  std::vector<double> distance(cells);
  for (std::size_t c = 0; c < cells; ++c) {
    distance[c] = any ? std::sqrt(squared[c]) * resolution_ - 0.5 * resolution_ : far;
  }
  grid_ = NodeGrid(origin_.x() + 0.5 * resolution_, origin_.y() + 0.5 * resolution_, resolution_,
                   width_, height_, std::move(distance));
}

bool DistanceField::Occupied(const Eigen::Vector2d& p) const {
  const double fi = std::floor((p.x() - origin_.x()) / resolution_);
  const double fj = std::floor((p.y() - origin_.y()) / resolution_);
  if (!(fi >= 0 && fj >= 0 && fi < width_ && fj < height_)) return false;
  return obstacle_[static_cast<std::size_t>(fj) * width_ + static_cast<std::size_t>(fi)] != 0;
}

Eigen::Vector2d DistanceField::hi() const {
  return origin_ + resolution_ * Eigen::Vector2d(width_, height_);
}

}  // namespace sigmaplan
