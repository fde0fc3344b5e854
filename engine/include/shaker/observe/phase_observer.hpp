#pragma once
// The phases of the gas along x, found online from rho(x, t) (analysis/phase_regions.hpp,
// phase_tracker.hpp): each sample's rho(x) in bins of `bin_width`, taken in the gas's
// frame (moved with the integral of its mean x velocity: on a table tilted along the
// periodic x the whole gas falls, and its phases are the flat table's), smoothed along x over
// `smooth_x` and in time over `smooth_t` (an exponential mean), is split at a threshold,
// either given (between the coexisting densities of the equation of state) or Otsu's
// split of the smoothed rows of the last `split_window` time units, taken only where
// those rows hold two phases (a two-Gaussian mixture with Ashman's D > 2, kept while
// D > 1.5: analysis::keeps_two_phases); the regions,
// at least `min_width` wide and reaching halfway from the threshold to their phase's mean
// (hysteresis: a streak that just crosses the threshold is none), are followed in time and count once they have lived
// `persistence`. The phases' densities are the means of the smoothed row over the
// interiors of the confirmed regions of each kind (a smoothing length in from each
// edge, where the row is the phase's own and not a blend across the interface). Written
// per sample under /phases (docs/output.md); summary lines `nucleation time` (the birth
// of the first confirmed region of either kind), `bubbles`,
// `dense regions`, `bubble density`, `dense density`, `bubble edge speed` (how fast the
// edges of the living bubbles move apart over the last split window: positive while
// they grow), and of the first confirmed bubble: `front speed` (how fast its
// densification fronts run away from its centre) and, after they have met, `size
// oscillation period` and `size oscillation damping time` (analysis/bubble_dynamics.hpp;
// nan where the run shows none).
#include <array>
#include <deque>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "shaker/analysis/phase_tracker.hpp"
#include "shaker/io/run_output.hpp"
#include "shaker/observe/sample_view.hpp"
#include "shaker/sim/pair_needs.hpp"

namespace shaker {

struct PhaseSettings {
  double bin_width = 10;
  double smooth_x = 30;
  double smooth_t = 100;
  double split_window = 2000;
  double persistence = 500;
  double min_width = 40;
  std::optional<double> threshold;  // none: from the run's own rows
};

class PhaseObserver {
 public:
  static constexpr PairNeeds pair_needs{};
  static constexpr bool field_cadence = true;
  static constexpr const char* name = "phases";
  static constexpr std::array<const char*, 1> outputs{"/phases"};

  explicit PhaseObserver(const PhaseSettings& s = {});

  void sample(const SampleView& s, RunOutput& out);
  // The same from a row of rho(x) at time t, `bins_for(lx)` bins over the box's length,
  // taken in the gas's frame (a run's stored rho(x, t), summed into the observer's bins
  // and moved by follow_flow(), analysed again).
  void sample_row(double t, double lx, std::span<const double> density, RunOutput& out);
  // The gas's mean x velocity at time t, before the row of t: returns where the gas's
  // frame is then (its displacement by the mean flow since the first row). The rows are
  // taken in that frame, so that on a table tilted along the periodic x, where the whole
  // gas falls, its phases are found as on the flat table (tests/gravity_test.cpp).
  double follow_flow(double t, double mean_flow);
  std::size_t bins_for(double lx) const;
  void summarize(const SampleView&, Summary& summary) const { summarize(summary); }
  void summarize(Summary& summary) const;
  // At the end of a completed run: every confirmed region's history under /phases/regions.
  void write(const SampleView&, RunOutput& out) const { write(out); }
  void write(RunOutput& out) const;
  void save(hid_t g) const;
  void load(hid_t g, RunOutput& out);

  const analysis::PhaseTracker& tracker() const { return tracker_; }

 private:
  std::string format_persistence() const;
  analysis::TrackerSettings tracker_settings(double dx, std::size_t min_bins) const;

  PhaseSettings s_;
  analysis::PhaseTracker tracker_;
  std::vector<double> smoothed_;  // the time-smoothed row
  double last_time_ = 0;
  double carried_ = 0, last_flow_ = 0;  // the gas's displacement by its mean flow, the flow at last_time_
  bool started_ = false;
  std::deque<double> window_times_;
  std::deque<std::vector<double>> window_rows_;  // smoothed rows of the split window
  analysis::PhaseSplit last_split_;
  bool two_phases_ = false;
  double bubble_density_ = 0, dense_density_ = 0;  // nan while no region of the kind is confirmed

  // Mean of the smoothed row over the interiors of the current confirmed regions of a kind.
  double interior_density(bool dilute) const;
};

}  // namespace shaker
