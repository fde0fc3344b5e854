#pragma once
// What a sample of the normal form reports besides H: the extremes of u and the number
// of bubbles.
#include <cstddef>
#include <span>

namespace shaker::continuum {

struct FieldRange {
  double min = 0, max = 0;
};
FieldRange field_range(std::span<const double> u);

// Bubbles of the minority phase. The Maxwell point is u = 0 and the coexisting phases are
// u = +- sqrt(-eps), so the minority phase is the sign opposite to the mean (u < 0 for a
// mean >= 0, as in the paper's runs). A bubble is a maximal run of grid points (periodic)
// on the minority side of 0 that reaches past the threshold
//   theta = sqrt(|eps|) / 2
// (half-way to the coexisting phase): a hysteresis, so that noise about a uniform state
// and the small ripples of the densification waves, which cross 0 without leaving it by
// more than theta, count no bubble, and a bubble does not split where noise crosses 0
// within it, as long as it stays on its side. A field entirely on the minority side is
// one bubble if it reaches theta.
std::size_t count_bubbles(std::span<const double> u, double mean, double eps);

}  // namespace shaker::continuum
