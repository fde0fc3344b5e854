#pragma once
// The DEM's streams over all disks: the drift of a block, and the largest displacement
// since the last list build. Plain functions of restrict pointers, so that they vectorize.
#include <algorithm>
#include <bit>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "shaker/util/parallel.hpp"

namespace shaker {

// x += dt v over [b, e) (after v += kick g under a body force); returns the largest |v|^2
// of the block. The maximum is taken over the bit patterns as integers, which order like
// the values for non-negative doubles: an integer maximum vectorizes, a floating-point one
// does not without -ffast-math. Under a body force it also sums the block's displacement
// (moved_x, moved_y), for the work of the force: a floating-point sum, which does not
// vectorize, paid only by the scenes with one.
template <bool with_body_force>
double drift_block(double* __restrict x, double* __restrict y, double* __restrict vx, double* __restrict vy,
                   std::size_t b, std::size_t e, double dt, double kick_gx, double kick_gy, double& moved_x,
                   double& moved_y) {
  std::int64_t fastest = 0;
  double sum_vx = 0, sum_vy = 0;
  for (std::size_t i = b; i < e; ++i) {
    if constexpr (with_body_force) {
      vx[i] += kick_gx;
      vy[i] += kick_gy;
      sum_vx += vx[i];
      sum_vy += vy[i];
    }
    x[i] += dt * vx[i];
    y[i] += dt * vy[i];
    fastest = std::max(fastest, std::bit_cast<std::int64_t>(vx[i] * vx[i] + vy[i] * vy[i]));
  }
  if constexpr (with_body_force) {
    moved_x = dt * sum_vx;
    moved_y = dt * sum_vy;
  }
  return std::bit_cast<double>(fastest);
}

// The largest distance of a disk of [first, end) (past the last: to the last) from its
// position at the last list build (x_ref, y_ref).
inline double largest_displacement(const std::vector<double>& x_now, const std::vector<double>& y_now,
                                   const std::vector<double>& x_ref, const std::vector<double>& y_ref,
                                   std::size_t first = 0, std::size_t end = SIZE_MAX) {
  end = std::min(end, x_now.size());
  first = std::min(first, end);
  const double d2 = reduce_any_split(
      end - first, 0.0,
      [&](std::size_t kb, std::size_t ke, double acc) {
        const std::size_t b = first + kb, e = first + ke;
        const double* __restrict x = x_now.data();
        const double* __restrict y = y_now.data();
        const double* __restrict xr = x_ref.data();
        const double* __restrict yr = y_ref.data();
        std::int64_t largest = std::bit_cast<std::int64_t>(acc);  // as in drift_block
        for (std::size_t i = b; i < e; ++i) {
          const double dx = x[i] - xr[i], dy = y[i] - yr[i];
          largest = std::max(largest, std::bit_cast<std::int64_t>(dx * dx + dy * dy));
        }
        return std::bit_cast<double>(largest);
      },
      [](double a, double b) { return std::max(a, b); });
  return std::sqrt(d2);
}

}  // namespace shaker
