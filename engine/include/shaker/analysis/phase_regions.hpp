#pragma once
// The phases of a row of rho(x) (periodic in x): where the gas is dilute (a bubble) and
// where it is dense. The pieces the phase-detection observer composes:
//   - smoothing along x (a periodic running mean over a stated length);
//   - a threshold between the phases, either given (e.g. between the coexisting densities
//     of the equation of state) or derived from the values' own distribution by Otsu's
//     split, accepted only when the distribution has two phases: a mixture of two
//     Gaussians fitted to it (maximum likelihood, started from Otsu's classes) has them
//     apart by Ashman's D > 2, where a mixture has two clear modes, and neither holds
//     less than 5% of the values. (D of Otsu's classes themselves is no test: the two
//     halves of one Gaussian have D = 2.65.) The fluctuating homogeneous gas has one
//     phase;
//   - the regions: maximal periodic runs on either side of the threshold at least
//     `min_width` long, narrower excursions being absorbed into their surroundings; with
//     hysteresis (`PhaseCores`), a run counts only if it reaches into its phase's core,
//     so that a streak of the dense gas that dips just below the threshold is not a
//     bubble (Canny's two-threshold rule, along x).
#include <cstddef>
#include <limits>
#include <optional>
#include <span>
#include <vector>

namespace shaker::analysis {

// Periodic running mean over `window` bins (odd; 1 leaves the row as it is).
std::vector<double> smooth_periodic(std::span<const double> row, std::size_t window);

struct PhaseSplit {
  double threshold = 0;                // Otsu's
  double low_mean = 0, high_mean = 0;  // of the fitted mixture's components
  double low_weight = 0;               // of the lower component
  double separation = 0;               // Ashman's D = sqrt(2) |m1 - m2| / sqrt(s1^2 + s2^2)
  bool bimodal = false;                // D > 2, both components at least 5% of the values
};
// Whether a gas already found in two phases still holds them: the split's mixture
// apart by D > 1.5 with both components at least 5% of the values. Two phases are found
// at D > 2 and kept down to 1.5 (a Schmitt trigger), so that a separation whose D wanders
// about 2 (a skewed dense phase) is not lost and found again row after row.
bool keeps_two_phases(const PhaseSplit& split);

// Otsu's threshold (the split of the values into two classes that maximizes the variance
// between them, over `candidates` cut points between the smallest and largest value: a
// histogram of candidates + 1 classes), then the two-Gaussian mixture fitted to that
// histogram.
PhaseSplit split_phases(std::span<const double> values, std::size_t candidates = 256);

struct Region {
  std::size_t first = 0, bins = 0;  // bins [first, first + bins) modulo the row's length
  bool dilute = false;              // below the threshold
  double mean = 0;                  // of the row over the region
};
// How deep a run must reach to be a region: a dilute run must hold a value below
// `dilute_below`, a dense one a value above `dense_above`. The defaults accept every run.
struct PhaseCores {
  double dilute_below = std::numeric_limits<double>::infinity();
  double dense_above = -std::numeric_limits<double>::infinity();
};
// The cores of a split into two phases: halfway from the threshold to each phase's mean.
PhaseCores cores_of(const PhaseSplit& split, double threshold);

// The regions of `row` about `threshold`, in order from the one that starts at or after
// bin 0 (a region across the seam is one region and is listed first if it covers bin 0).
// Runs shorter than `min_bins`, or that do not reach into their phase's core, take the
// side of their neighbours (the shortest first), then neighbouring runs on the same side
// merge. A row entirely on one side is one region.
std::vector<Region> find_regions(std::span<const double> row, double threshold, std::size_t min_bins,
                                 const PhaseCores& cores = {});

}  // namespace shaker::analysis
