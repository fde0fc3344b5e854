#pragma once
// The simulation box: [0, lx) periodic in x; [0, ly] bounded by walls or periodic in y.
#include <cmath>

namespace shaker {

struct Box {
  double lx = 0;
  double ly = 0;
  bool periodic_y = false;

  double area() const { return lx * ly; }
  // Minimum-image separation along a periodic axis of length l.
  static double minimum_image(double d, double l) { return d - l * std::nearbyint(d / l); }
  static double wrap(double x, double l) { return x - l * std::floor(x / l); }
};

}  // namespace shaker
