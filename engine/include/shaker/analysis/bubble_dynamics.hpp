#pragma once
// How a bubble moves, read off the rows of rho(x, t) and its tracked history
// (phase_tracker.hpp):
//   - its densification fronts: the gas a growing bubble pushes out piles up in a
//     compressed layer next to it, whose outer edge (the front) runs into the untouched
//     metastable gas faster than the bubble's own edge. On each side the front is the
//     best two-level step fitted to the row across the adjoining dense region (least
//     squares, the change point of a mean shift), from a margin past the bubble's edge
//     to half way to the next bubble: the inner level must lie above the outer one by
//     more than its noise allows. Once the two fronts of a bubble meet (the layer fills
//     the dense region), there is no front;
//   - speeds, as Theil-Sen slopes (the median of the pairwise slopes), which the odd
//     misplaced front of a noisy row does not pull;
//   - the damped oscillation of its size after the fronts have come back through the
//     periodic boundary: W(t) - (a + b t) = A exp(-t / tau) cos(2 pi t / P + phi),
//     fitted by least squares over a grid of (P, tau), the linear parameters solved at
//     each node.
#include <cstddef>
#include <optional>
#include <span>

namespace shaker::analysis {

struct Step {
  std::size_t at = 0;           // first bin of the outer level
  double inner = 0, outer = 0;  // the two levels
  double significance = 0;      // (inner - outer) over its standard error
};

// The best step down of `profile` (inner part first), the two parts at least `min_bins`
// long; `correlation` is the number of neighbouring bins that share their noise (the
// smoothing window), by which the error of each level's mean grows. None when the
// profile is shorter than 2 min_bins or no split steps down.
std::optional<Step> fit_step(std::span<const double> profile, std::size_t min_bins, double correlation = 1);

// A front is taken only where the step is this many standard errors deep.
inline constexpr double front_significance = 3;

// The median of the slopes between every pair of points with different x: robust to up
// to 29% of outliers. Nan with fewer than two distinct x. Of a longer series, every
// stride-th point, at most theil_sen_points of them (the pairs are held in memory).
inline constexpr std::size_t theil_sen_points = 2000;
double theil_sen_slope(std::span<const double> x, std::span<const double> y);

struct DampedOscillation {
  double period = 0, damping_time = 0;  // P and tau (infinite: undamped)
  double amplitude = 0;                 // A at the first point
  double explained = 0;                 // share of the detrended variance the oscillation holds
};

// The damped oscillation of y(t) about its linear trend, for periods from four sample
// intervals to a third of the span (three periods seen at least). None with fewer than
// 12 points or a flat y. Of a longer series, every stride-th point, at most
// oscillation_points of them.
inline constexpr std::size_t oscillation_points = 4000;
std::optional<DampedOscillation> fit_damped_oscillation(std::span<const double> t, std::span<const double> y);

}  // namespace shaker::analysis
