#include "shaker/continuum/normal_form_diagnostics.hpp"

#include <algorithm>
#include <cmath>

namespace shaker::continuum {

FieldRange field_range(std::span<const double> u) {
  if (u.empty()) return {};
  const auto [lo, hi] = std::minmax_element(u.begin(), u.end());
  return {*lo, *hi};
}

std::size_t count_bubbles(std::span<const double> u, double mean, double eps) {
  const std::size_t n = u.size();
  if (n == 0) return 0;
  const double sign = mean >= 0 ? 1 : -1, theta = std::sqrt(std::abs(eps)) / 2;
  auto minority = [&](std::size_t i) { return sign * u[i] < 0; };
  auto deep = [&](std::size_t i) { return sign * u[i] < -theta; };
  // Start the scan on a point of the majority side, so that no run is cut by the seam.
  std::size_t start = n;
  for (std::size_t i = 0; i < n; ++i)
    if (!minority(i)) {
      start = i;
      break;
    }
  if (start == n) return std::any_of(u.begin(), u.end(), [&](double v) { return sign * v < -theta; }) ? 1 : 0;
  std::size_t bubbles = 0;
  bool in_run = false, run_deep = false;
  for (std::size_t step = 1; step <= n; ++step) {
    const std::size_t i = (start + step) % n;
    if (minority(i)) {
      in_run = true;
      run_deep = run_deep || deep(i);
    } else {
      if (in_run && run_deep) ++bubbles;
      in_run = run_deep = false;
    }
  }
  return bubbles;  // the scan ends on `start`, a majority point, so every run is closed
}

}  // namespace shaker::continuum
