#pragma once
// The van der Waals analysis of a measured equation of state p_xx(n0) at one dissipation:
// is there a loop, where are its spinodals (d p / d n0 = 0), its Maxwell point (the
// inflection between them) and the coexisting densities (equal areas), each with a
// bootstrap error over the independent seeds; and, over several dissipations, the
// critical point where the loop is born.
//
// Why equal areas in the (n0, p_xx) plane: in the normal form (docs/physics.md, Eq. 4) a
// stationary front has j = 0 and d_x (eps u + u^3 - d_xx u) = 0, so f(u) - d_xx u = P, a
// constant, with f(u) = eps u + u^3 the local part of the momentum flux, which plays the
// part of p_xx. Multiplying by d_x u and integrating across the front from one phase to
// the other, where d_x u vanishes, leaves integral (f(u) - P) du = 0: the coexistence
// pressure P cuts equal areas from the loop of f against u, that is of p_xx against n0.
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "shaker/analysis/curve_fit.hpp"

namespace shaker::analysis {

// One density of a sweep: p_xx of each independent run (seed) there.
struct StatePoint {
  double n0 = 0;
  std::vector<double> per_seed;
};

struct Estimate {
  double value = 0, error = 0;  // error: standard deviation over the bootstrap resamples
};

struct LoopSettings {
  int degree = 5;  // of the polynomial fitted to p_xx(n0)
  // A loop is declared when the fitted slope at its steepest descent is negative by more
  // than this many standard errors (one-sided; 3 is p < 0.0014 at the one density the
  // fit picks, looser as that density is chosen from the data, hence the bootstrap's
  // loop_share below as a second opinion).
  double significance = 3;
  int resamples = 400;     // bootstrap resamples over the seeds of each point
  std::uint64_t seed = 1;  // of the resampling
  // Only the densities from fit_n0_min to fit_n0_max are fitted: one polynomial over the
  // whole sweep bends to fit its far ends too (the densest points, where another model
  // takes over), and moves the spinodals with them; a narrower range shows by how much.
  double fit_n0_min = 0;
  double fit_n0_max = std::numeric_limits<double>::infinity();
  bool fits(double n0) const { return n0 >= fit_n0_min && n0 <= fit_n0_max; }
  bool fits_all() const { return fit_n0_min <= 0 && fit_n0_max == std::numeric_limits<double>::infinity(); }
};

// What one fit says.
struct LoopShape {
  bool loop = false;
  double steepest_n0 = 0, steepest_slope = 0, steepest_slope_error = 0;
  // With a loop: the spinodals bracket the falling branch, the Maxwell point lies between
  // them, and the coexisting densities are found when both lie inside the sweep's range
  // (otherwise coexistence_found is false).
  double spinodal_low = 0, spinodal_high = 0, maxwell = 0;
  // The loop's extremes, the fit at the spinodals: its local maximum (at spinodal_low)
  // and minimum (at spinodal_high), and its relative depth (top - bottom) / top, the
  // few per cent on which the physics is decided.
  double loop_top = 0, loop_bottom = 0, loop_depth = 0;
  // The normal form's reading of the loop: near the Maxwell point the curve is the cubic
  // p_xx - p_M = b d + c d^3 (d = n0 - n_M; b the fit's slope there, c its third
  // derivative / 6), which is the normal form's eps u + u^3 with u ~ d and eps ~ b / c,
  // whose phases u = +- sqrt(-eps) sit at n_M +- sqrt(-b / c). Where these differ from the
  // equal-area densities, the loop is not the symmetric cubic of the normal form: higher
  // orders in d matter at this distance from the critical point.
  double normal_form_b = 0, normal_form_c = 0;
  double normal_form_low = 0, normal_form_high = 0;  // nan unless b < 0 < c
  bool coexistence_found = false;
  double coexistence_low = 0, coexistence_high = 0, coexistence_pressure = 0;
};

struct LoopAnalysis {
  PolynomialFit fit;   // of the seed means, weighted by their standard errors
  LoopShape shape;     // of that fit
  double loop_share = 0;  // of the bootstrap resamples whose fit has a loop too
  // With a loop, over the resamples that have one (and coexistence where found):
  Estimate spinodal_low, spinodal_high, maxwell, loop_top, loop_bottom, loop_depth;
  Estimate normal_form_low, normal_form_high;
  Estimate coexistence_low, coexistence_high, coexistence_pressure;
};

// The shape of a fitted curve over [n_min, n_max].
LoopShape loop_shape(const PolynomialFit& fit, double n_min, double n_max, double significance);

// Fits the points within the settings' range of n0 (the others are left out). Throws
// std::invalid_argument (naming the problem) for fewer than degree + 2 points in it or a
// point with fewer than two seeds (no error without them).
LoopAnalysis analyse_loop(const std::vector<StatePoint>& points, const LoopSettings& settings = {});

// The critical point from the curves at several dissipations q: the slope of p_xx(n0) at
// its steepest descent (the inflection) is, in mean field, linear in q - q_c and changes
// sign at q_c. A weighted line through it at the q on either side of the first loop (up to
// two on each side) gives q_c; the density of the steepest descent, interpolated there,
// n_c. `bracketed`: the sweep has a q without a loop below one with a loop. The spinodals
// are no measure here: they close as sqrt(q - q_c) only very near q_c, and a sweep
// samples q farther out, where the loop's width barely changes.
struct CriticalPoint {
  bool bracketed = false;
  Estimate q, n0;
  // How many q the line went through: with 2 it is an interpolation, and its error knows
  // nothing of how far the slope is from linear between them.
  int q_used = 0;
};
CriticalPoint critical_point(const std::vector<double>& q, const std::vector<LoopAnalysis>& loops);

}  // namespace shaker::analysis
