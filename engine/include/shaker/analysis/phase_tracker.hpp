#pragma once
// The phase regions of rho(x, t) followed in time: each row's regions
// (phase_regions.hpp) are matched to the regions of the row before by overlap, so that a
// bubble keeps its identity while it grows, moves across the seam, merges or splits, and
// counts only once it has lived `persistence` time units without drifting: a light patch
// of the fluctuating gas that crosses the threshold for a moment, or that is carried
// along by the gas's streaks, is no bubble.
#include <array>
#include <cstddef>
#include <optional>
#include <span>
#include <vector>

#include "shaker/analysis/bubble_dynamics.hpp"
#include "shaker/analysis/phase_regions.hpp"

namespace shaker::analysis {

struct TrackerSettings {
  double dx = 1;             // bin width
  double persistence = 500;  // time a region must live to count
  std::size_t min_bins = 1;  // narrowest region (find_regions)
  // A region counts only while its centre has moved less than this share of its width
  // over the last `persistence` (in the frame of the rows): a light patch carried along
  // by the gas's streaks drifts past, a bubble stands and grows about its centre.
  double max_drift = 0.5;
  // Where a bubble's densification fronts are looked for (bubble_dynamics.hpp): from this
  // many bins past its edge (where the row is no longer a blend across the interface),
  // in a row whose noise `smoothing_bins` neighbouring bins share.
  std::size_t front_margin_bins = 1;
  std::size_t smoothing_bins = 1;
};

struct TrackedRegion {
  int id = 0;
  bool dilute = false;
  double born = 0, last_seen = 0;
  bool alive = true;
  bool confirmed = false;  // has lived `persistence`, standing
  // Its edges over time, unwrapped (continuous across the seam: left may run below 0 or
  // past the box), and its mean density, one entry per row it was seen in.
  std::vector<double> times, left, right, mean;
  // A bubble's densification fronts, unwrapped like its edges, nan where there is none
  // (the dense regions hold none).
  std::vector<double> front_left, front_right;
  // Where the frame of the rows was then (add()'s `carried`): a position in the table is
  // the stored one plus this.
  std::vector<double> carried;
  double width() const { return right.back() - left.back(); }
};

// The speed at which a region's edges move apart, each (half its fitted rate of growth),
// by least squares over the entries of its history at times >= since; nan with fewer
// than two entries there. Positive for a growing region.
double edge_speed(const TrackedRegion& region, double since);

// How fast a bubble's fronts run away from its centre: the Theil-Sen slope of each side's
// distance from the centre over the entries where that side had a front, averaged over
// the sides that had one from within `min_span` of the bubble's birth, in at least 5
// entries spanning `min_span` and in at least half the entries between its first and
// last, running away faster than the bubble's edge over them; nan if neither did.
double front_speed(const TrackedRegion& bubble, double min_span);
// The same for each side (left, right): nan for a side that had no such front.
std::array<double, 2> side_front_speeds(const TrackedRegion& bubble, double min_span);

// The damped oscillation of a bubble's width after its fronts have met (the last entry
// by which at least half the entries of the `window` before it had a front), or over its
// whole history if it never had any; none unless the fit holds at least half the
// detrended variance (bubble_dynamics.hpp).
std::optional<DampedOscillation> size_oscillation(const TrackedRegion& bubble, double window);

class PhaseTracker {
 public:
  explicit PhaseTracker(const TrackerSettings& s) : s_(s) {}
  const TrackerSettings& settings() const { return s_; }

  // A row of rho(x) (smoothed as the caller chose) at time t, split at `threshold` with
  // the hysteresis of `cores` (find_regions). A row on one side of it everywhere is a
  // uniform background: no region. The row may be taken in a moving frame (the gas's,
  // on a table tilted along the periodic x, where the whole gas falls): `carried` is
  // where that frame is, recorded with each entry.
  void add(double t, std::span<const double> row, double threshold, const PhaseCores& cores = {},
           double carried = 0);
  // A row in which no two phases were found: every region ends.
  void add_uniform(double t);

  const std::vector<TrackedRegion>& tracks() const { return tracks_; }
  // The regions of the last row, and the track each continues (indices into tracks()).
  const std::vector<Region>& current_regions() const { return last_regions_; }
  const std::vector<std::size_t>& current_tracks() const { return alive_; }

  // All the tracker holds, for a checkpoint; restore() throws std::invalid_argument
  // (naming the field) for a state that breaks its invariants.
  struct State {
    std::vector<TrackedRegion> tracks;
    std::vector<std::size_t> alive;      // indices into tracks
    std::vector<Region> last_regions;    // one per alive track
    std::size_t bins = 0;
    int next_id = 1;
  };
  State state() const { return {tracks_, alive_, last_regions_, bins_, next_id_}; }
  void restore(State s);
  // The living confirmed regions of one kind.
  std::size_t confirmed(bool dilute) const;
  // When the first region of that kind that was ever confirmed was born (the nucleation
  // time of the first bubble, for dilute regions).
  std::optional<double> first_confirmed_birth(bool dilute) const;

 private:
  bool stands(const TrackedRegion& tr, double t) const;
  TrackerSettings s_;
  std::vector<TrackedRegion> tracks_;
  std::vector<std::size_t> alive_;  // indices into tracks_
  std::vector<Region> last_regions_;  // of the previous row, aligned with alive_
  std::size_t bins_ = 0;
  int next_id_ = 1;
};

}  // namespace shaker::analysis
