#pragma once
// Where a uniform state of the normal form stands (the paper's Fig. 5b): stable to small
// noise and to a finite nucleus, separating from small noise (inside the spinodal), or
// separating only after a finite nucleus (metastable, between spinodal and coexistence).
// Mean field draws the lines: the spinodal eps = -3 u^2 (d(eps u + u^3)/du = 0) and the
// coexistence eps = -u^2 (the phases u = +- sqrt(-eps) of the Maxwell construction about
// u = 0). A probe runs the equation and asks what it does, so a finite run can disagree
// with the lines near them: just inside the spinodal, noise grows too slowly to separate
// within t_end; just inside coexistence, the critical nucleus outgrows the nucleus tried.
#include <cstddef>
#include <cstdint>

#include "shaker/continuum/normal_form_parameters.hpp"

namespace shaker::continuum {

enum class Stability : int { stable = 0, metastable = 1, unstable = 2 };
const char* name(Stability s);

// What the mean-field lines say of a uniform state `mean` at `eps`.
Stability predicted_stability(double eps, double mean);

struct StabilityProbe {
  double t_end = 3.5e5;
  double noise = 1e-3;  // uniform in [-noise, noise] per grid value, both runs
  std::uint64_t seed = 1;
  // The nucleus: a Gaussian dip to the other coexisting phase (depth mean + sqrt|eps|)
  // with a standard deviation of this many gradient lengths 1 / sqrt|eps|.
  double nucleus_lengths = 4;
};

struct ProbeResult {
  Stability stability = Stability::stable;
  std::size_t bubbles_from_noise = 0, bubbles_from_nucleus = 0;  // at t_end (count_bubbles)
  double u_min_noise = 0, u_max_noise = 0;
  double dt = 0;  // the step the runs took
};

// Runs `mean` with noise, then with noise and the nucleus, each to probe.t_end. The step
// is p.dt, or less where p.dt would be unstable at the amplitude the runs can reach
// (half the limit then). Needs eps != 0 (the phases and the bubble threshold scale with
// sqrt|eps|); throws std::invalid_argument otherwise.
ProbeResult probe_stability(const NormalFormParameters& p, double mean, const StabilityProbe& probe);

// The steps probe_stability takes for `mean`: the smaller of its two runs' (p.dt, or half
// the stability limit at the amplitude a run can reach), so that a caller can refuse a
// cell whose runs would take more steps than it allows before any cell runs.
double probe_time_step(const NormalFormParameters& p, double mean, const StabilityProbe& probe);

}  // namespace shaker::continuum
