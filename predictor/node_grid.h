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
    return Frame<T>(*this).At(x, y);
  }

  /// Lookup of n points at once, out[l] = Lookup(x[l], y[l]): the same
  /// arithmetic from locals, so that the compiler vectorises the loop (with
  /// gathers) instead of reloading the members after every store.
  template <typename T>
  void LookupLanes(const T* __restrict x, const T* __restrict y, T* __restrict out, int n) const {
    const Frame<T> frame(*this);
    for (int l = 0; l < n; ++l) out[l] = frame.At(x[l], y[l]);
  }

  /// Lookup, and the gradient of the same interpolant: inside, the bilinear
  /// patch's derivatives (constant across a cell along its own axis);
  /// outside, the straight part's along an axis clamped to the grid.
  template <typename T>
  T LookupWithGradient(T x, T y, T* gx, T* gy) const {
    return Frame<T>(*this).At(x, y, gx, gy);
  }

  /// LookupWithGradient of n points at once, vectorised as LookupLanes.
  template <typename T>
  void LookupWithGradientLanes(const T* __restrict x, const T* __restrict y, T* __restrict out,
                               T* __restrict gx, T* __restrict gy, int n) const {
    const Frame<T> frame(*this);
    for (int l = 0; l < n; ++l) out[l] = frame.At(x[l], y[l], &gx[l], &gy[l]);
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

  // The grid's geometry in T, and the values: what one lookup reads.
  template <typename T>
  struct Frame {
    explicit Frame(const NodeGrid& g)
        : x0(static_cast<T>(g.x0_)),
          y0(static_cast<T>(g.y0_)),
          h(static_cast<T>(g.h_)),
          x1(x0 + h * static_cast<T>(g.nx_ - 1)),
          y1(y0 + h * static_cast<T>(g.ny_ - 1)),
          nx(g.nx_),
          ny(g.ny_),
          v(g.Values<T>()) {}

    T At(T x, T y) const {
      T gx, gy;
      return At(x, y, &gx, &gy);  // the gradient's arithmetic is dead here: removed
    }

    T At(T x, T y, T* gx, T* gy) const {
      // A NaN coordinate lands on the grid's edge and the straight part
      // keeps the NaN (as fmin(fmax(x, x0), x1), but inline: fminf and fmaxf
      // are calls without -ffinite-math-only).
      const T cx = x > x0 ? (x < x1 ? x : x1) : x0, cy = y > y0 ? (y < y1 ? y : y1) : y0;
      const T ox = x - cx, oy = y - cy;
      const T outside = std::sqrt(ox * ox + oy * oy);
      const T fx = (cx - x0) / h, fy = (cy - y0) / h;
      const int i = std::min(static_cast<int>(fx), nx - 2);
      const int j = std::min(static_cast<int>(fy), ny - 2);
      const T tx = fx - static_cast<T>(i), ty = fy - static_cast<T>(j);
      // 32-bit offsets (the grid has fewer than 2^31 nodes): gathers with
      // 32-bit indices hold twice the lanes.
      const int at = j * nx + i;
      const T v00 = v[at], v10 = v[at + 1], v01 = v[at + nx], v11 = v[at + nx + 1];
      const T bottom = v00 + tx * (v10 - v00);
      const T top = v01 + tx * (v11 - v01);
      const T inv_h = T(1) / h;
      *gx = ox != T(0) ? ox / outside : ((v10 - v00) + ty * ((v11 - v01) - (v10 - v00))) * inv_h;
      *gy = oy != T(0) ? oy / outside : (top - bottom) * inv_h;
      return bottom + ty * (top - bottom) + outside;
    }

    T x0, y0, h, x1, y1;
    int nx, ny;
    const T* v;
  };

  double x0_{0.0}, y0_{0.0}, h_{0.1};
  int nx_{0}, ny_{0};
  std::vector<double> value_;
  std::vector<float> value_f_;  ///< the same, rounded to float
};

}  // namespace sigmaplan
