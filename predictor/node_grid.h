// Values at the nodes of a regular grid, looked up with bilinear
// interpolation: inside the rollouts' innermost loops (the goal field, the
// obstacle distance field), in double or, from a float copy, in float.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <type_traits>
#include <utility>
#include <vector>

namespace sigmaplan {

class NodeGrid {
 public:
  NodeGrid() = default;
  /// nx, ny >= 2 nodes spaced h > 0 from (x0, y0); value of node (i, j) at
  /// values[j * nx + i].
  NodeGrid(double x0, double y0, double h, int nx, int ny, std::vector<double> values)
      : x0_(x0),
        y0_(y0),
        h_(h),
        nx_(nx),
        ny_(ny),
        value_(std::move(values)),
        value_f_(value_.begin(), value_.end()) {}

  /// Bilinear inside the grid; outside, the value at the nearest point of
  /// the grid plus the straight distance to it. Inline: hot loops call it.
  template <typename T>
  T Lookup(T x, T y) const {
    const T h = static_cast<T>(h_);
    const T x0 = static_cast<T>(x0_), y0 = static_cast<T>(y0_);
    const T x1 = x0 + h * static_cast<T>(nx_ - 1), y1 = y0 + h * static_cast<T>(ny_ - 1);
    // A NaN coordinate lands on the grid's edge and the straight part keeps
    // the NaN (as fmin(fmax(x, x0), x1), but inline: fminf and fmaxf are
    // calls without -ffinite-math-only).
    const T cx = x > x0 ? (x < x1 ? x : x1) : x0, cy = y > y0 ? (y < y1 ? y : y1) : y0;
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

  int nx() const { return nx_; }
  int ny() const { return ny_; }
  double x0() const { return x0_; }
  double y0() const { return y0_; }
  double h() const { return h_; }
  double at(int i, int j) const { return value_[static_cast<std::size_t>(j) * nx_ + i]; }

 private:
  template <typename T>
  const T* Values() const {
    if constexpr (std::is_same_v<T, float>) {
      return value_f_.data();
    } else {
      return value_.data();
    }
  }

  double x0_{0.0}, y0_{0.0}, h_{0.1};
  int nx_{0}, ny_{0};
  std::vector<double> value_;
  std::vector<float> value_f_;  ///< the same, rounded to float
};

}  // namespace sigmaplan
