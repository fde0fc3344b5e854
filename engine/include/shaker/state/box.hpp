#pragma once
// The simulation box: [0, lx) periodic in x; [0, ly] bounded by walls or periodic in y.
// Every separation between two disks and every wrap into the box goes through here, so
// the engines, the neighbor lists, the checkpoint checks and the tests agree on the
// periodic images to the last bit.
#include <cmath>

namespace shaker {

// r_i - r_j, the nearest periodic image.
struct Separation {
  double dx = 0, dy = 0;
  double squared() const { return dx * dx + dy * dy; }
};

struct Box {
  double lx = 0;
  double ly = 0;
  bool periodic_y = false;

  double area() const { return lx * ly; }

  // The minimum image of the raw difference (dx, dy) = r_i - r_j. Inline and branch-free
  // in the hot loops (the compiler turns both selects into blends); forced inline, as a
  // call in the pair scan costs more than its body and keeps the loop from vectorizing, and
  // GCC's inliner gives up on it inside the step's larger functions.
  [[gnu::always_inline]] Separation separation(double dx, double dy) const {
    return {minimum_image(dx, lx), periodic_y ? minimum_image(dy, ly) : dy};
  }
  // Into the box along the periodic axes; y is kept as it is between walls.
  double wrap_x(double x) const { return wrap(x, lx); }
  double wrap_y(double y) const { return periodic_y ? wrap(y, ly) : y; }

  // Minimum-image separation along a periodic axis of length l, for |d| < 3 l / 2: between
  // list builds positions stray at most skin / 2 outside the box, and l >= 3 (1 + skin).
  [[gnu::always_inline]] static double minimum_image(double d, double l) {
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
