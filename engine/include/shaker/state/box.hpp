#pragma once
// The simulation box: [0, lx) periodic in x; [0, ly] bounded by walls or periodic in y.
#include <cmath>

namespace shaker {

struct Box {
  double lx = 0;
  double ly = 0;
  bool periodic_y = false;

  double area() const { return lx * ly; }
  // Minimum-image separation along a periodic axis of length l, for |d| < 3 l / 2: between
  // list builds positions stray at most skin / 2 outside the box, and l >= 3 (1 + skin).
  static double minimum_image(double d, double l) {
    const double half = 0.5 * l;
    return d > half ? d - l : (d < -half ? d + l : d);
  }
  // Into [0, l). For x a hair below 0 (or below a multiple of l) x - l floor(x / l) rounds
  // to l itself (or below 0): that point is the seam, returned as 0.
  static double wrap(double x, double l) {
    const double r = x - l * std::floor(x / l);
    return r >= 0 && r < l ? r : 0.0;
  }
};

}  // namespace shaker
