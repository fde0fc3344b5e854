#include "shaker/analysis/equation_of_state.hpp"

#include <algorithm>
#include <cmath>
#include <iterator>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>

#include "shaker/analysis/mean_error.hpp"

namespace shaker::analysis {

namespace {

constexpr double nan = std::numeric_limits<double>::quiet_NaN();
constexpr int grid_cells = 2000;

// The largest root of f in [a, b], or NaN.
template <class F>
double last_root(F&& f, double a, double b) {
  const auto r = roots_in(f, a, b, grid_cells);
  return r.empty() ? nan : r.back();
}
template <class F>
double first_root(F&& f, double a, double b) {
  const auto r = roots_in(f, a, b, grid_cells);
  return r.empty() ? nan : r.front();
}

// Equal areas: P with integral_{n_l}^{n_h} (p - P) = 0, n_l <= s_low and n_h >= s_high
// the outer roots of p = P. The area falls as P rises, from positive near p(s_high) to
// negative near p(s_low).
void find_coexistence(const PolynomialFit& fit, double n_min, double n_max, LoopShape& s) {
  auto outer_roots = [&](double pressure, double& low, double& high) {
    low = last_root([&](double n) { return fit.value(n) - pressure; }, n_min, s.spinodal_low);
    high = first_root([&](double n) { return fit.value(n) - pressure; }, s.spinodal_high, n_max);
    return std::isfinite(low) && std::isfinite(high);
  };
  auto area = [&](double pressure, double low, double high) {
    return fit.integral(low, high) - pressure * (high - low);
  };
  double p_lo = fit.value(s.spinodal_high), p_hi = fit.value(s.spinodal_low);
  double low = 0, high = 0;
  for (int it = 0; it < 200 && p_hi - p_lo > 1e-14 * std::abs(p_hi); ++it) {
    const double p = 0.5 * (p_lo + p_hi);
    // Past the sweep's range on either side: the coexistence is not inside it.
    if (!outer_roots(p, low, high)) return;
    (area(p, low, high) > 0 ? p_lo : p_hi) = p;
  }
  const double p = 0.5 * (p_lo + p_hi);
  if (!outer_roots(p, low, high)) return;
  s.coexistence_found = true;
  s.coexistence_pressure = p;
  s.coexistence_low = low;
  s.coexistence_high = high;
}

struct Stats {
  std::vector<double> values;
  void add(double v) {
    if (std::isfinite(v)) values.push_back(v);
  }
  Estimate estimate(double central) const {
    if (values.size() < 2) return {central, nan};
    double mean = 0, s2 = 0;
    for (const double v : values) mean += v / values.size();
    for (const double v : values) s2 += (v - mean) * (v - mean);
    return {central, std::sqrt(s2 / (values.size() - 1))};
  }
};

// y = a + b x through points with errors, and the covariance of (a, b).
struct Line {
  double a = 0, b = 0, var_a = 0, var_b = 0, cov = 0;
};
Line fit_line(const std::vector<double>& x, const std::vector<double>& y, const std::vector<double>& err) {
  double s = 0, sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double w = 1 / (err[i] * err[i]);
    s += w, sx += w * x[i], sy += w * y[i], sxx += w * x[i] * x[i], sxy += w * x[i] * y[i];
  }
  const double d = s * sxx - sx * sx;
  return {(sxx * sy - sx * sxy) / d, (s * sxy - sx * sy) / d, sxx / d, s / d, -sx / d};
}

}  // namespace

LoopShape loop_shape(const PolynomialFit& fit, double n_min, double n_max, double significance) {
  LoopShape s;
  s.steepest_slope = std::numeric_limits<double>::infinity();
  for (int k = 0; k <= grid_cells; ++k) {
    const double n = n_min + (n_max - n_min) * k / grid_cells;
    const double slope = fit.slope(n);
    if (slope < s.steepest_slope) s.steepest_slope = slope, s.steepest_n0 = n;
  }
  s.steepest_slope_error = fit.slope_error(s.steepest_n0);
  s.loop = s.steepest_slope < -significance * s.steepest_slope_error;
  if (!s.loop) return s;
  auto slope = [&](double n) { return fit.slope(n); };
  s.spinodal_low = last_root(slope, n_min, s.steepest_n0);
  s.spinodal_high = first_root(slope, s.steepest_n0, n_max);
  s.maxwell = s.loop_top = s.loop_bottom = s.loop_depth = s.normal_form_low = s.normal_form_high = nan;
  if (!std::isfinite(s.spinodal_low) || !std::isfinite(s.spinodal_high)) return s;
  s.loop_top = fit.value(s.spinodal_low);
  s.loop_bottom = fit.value(s.spinodal_high);
  s.loop_depth = (s.loop_top - s.loop_bottom) / s.loop_top;
  // The inflection between the spinodals nearest the steepest descent (where it is, up to
  // the grid).
  const auto inflections = roots_in([&](double n) { return fit.curvature(n); }, s.spinodal_low, s.spinodal_high);
  s.maxwell = s.steepest_n0;
  for (const double n : inflections)
    if (std::abs(n - s.steepest_n0) < std::abs(s.maxwell - s.steepest_n0) || s.maxwell == s.steepest_n0) s.maxwell = n;
  s.normal_form_b = fit.slope(s.maxwell);
  s.normal_form_c = fit.third_derivative(s.maxwell) / 6;
  if (s.normal_form_b < 0 && s.normal_form_c > 0) {
    const double half_width = std::sqrt(-s.normal_form_b / s.normal_form_c);
    s.normal_form_low = s.maxwell - half_width;
    s.normal_form_high = s.maxwell + half_width;
  }
  find_coexistence(fit, n_min, n_max, s);
  return s;
}

LoopAnalysis analyse_loop(const std::vector<StatePoint>& all_points, const LoopSettings& settings) {
  std::vector<StatePoint> points;
  std::copy_if(all_points.begin(), all_points.end(), std::back_inserter(points),
               [&](const StatePoint& p) { return settings.fits(p.n0); });
  if (points.empty())
    throw std::invalid_argument(all_points.empty() ? "no state point to fit" : "no state point in the fit's range of n0");
  std::vector<double> n0, mean, error;
  for (const StatePoint& p : points) {
    if (p.per_seed.size() < 2)
      throw std::invalid_argument("n0 = " + std::to_string(p.n0) + " has " + std::to_string(p.per_seed.size()) +
                                  " seed(s): a standard error needs at least two");
    const MeanError m = mean_error(p.per_seed);
    n0.push_back(p.n0);
    mean.push_back(m.mean);
    error.push_back(m.error);
  }
  const double n_min = *std::min_element(n0.begin(), n0.end()), n_max = *std::max_element(n0.begin(), n0.end());
  LoopAnalysis a;
  a.fit = fit_polynomial(n0, mean, error, settings.degree);
  a.shape = loop_shape(a.fit, n_min, n_max, settings.significance);

  // Bootstrap over the seeds of each point; the weights stay the measured errors (a
  // resample's own spread can come out zero).
  std::mt19937_64 gen(settings.seed);
  Stats low, high, maxwell, top, bottom, depth, nf_low, nf_high, c_low, c_high, c_pressure;
  int loops = 0;
  std::vector<double> resampled(points.size());
  for (int r = 0; r < settings.resamples; ++r) {
    for (std::size_t i = 0; i < points.size(); ++i) {
      const auto& seeds = points[i].per_seed;
      double m = 0;
      for (std::size_t k = 0; k < seeds.size(); ++k) m += seeds[gen() % seeds.size()] / seeds.size();
      resampled[i] = m;
    }
    const LoopShape s = loop_shape(fit_polynomial(n0, resampled, error, settings.degree), n_min, n_max,
                                   settings.significance);
    if (!s.loop) continue;
    ++loops;
    low.add(s.spinodal_low), high.add(s.spinodal_high), maxwell.add(s.maxwell);
    top.add(s.loop_top), bottom.add(s.loop_bottom), depth.add(s.loop_depth);
    nf_low.add(s.normal_form_low), nf_high.add(s.normal_form_high);
    if (s.coexistence_found) c_low.add(s.coexistence_low), c_high.add(s.coexistence_high), c_pressure.add(s.coexistence_pressure);
  }
  a.loop_share = settings.resamples > 0 ? double(loops) / settings.resamples : 0;
  if (a.shape.loop) {
    a.spinodal_low = low.estimate(a.shape.spinodal_low);
    a.spinodal_high = high.estimate(a.shape.spinodal_high);
    a.maxwell = maxwell.estimate(a.shape.maxwell);
    a.loop_top = top.estimate(a.shape.loop_top);
    a.loop_bottom = bottom.estimate(a.shape.loop_bottom);
    a.loop_depth = depth.estimate(a.shape.loop_depth);
    a.normal_form_low = nf_low.estimate(a.shape.normal_form_low);
    a.normal_form_high = nf_high.estimate(a.shape.normal_form_high);
    if (a.shape.coexistence_found) {
      a.coexistence_low = c_low.estimate(a.shape.coexistence_low);
      a.coexistence_high = c_high.estimate(a.shape.coexistence_high);
      a.coexistence_pressure = c_pressure.estimate(a.shape.coexistence_pressure);
    }
  }
  return a;
}

CriticalPoint critical_point(const std::vector<double>& q, const std::vector<LoopAnalysis>& loops) {
  if (q.size() != loops.size()) throw std::invalid_argument("critical_point: q and loops differ in length");
  std::vector<std::size_t> order(q.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return q[a] < q[b]; });
  // The first q with a loop, above one without.
  std::size_t first = order.size();
  for (std::size_t k = 1; k < order.size(); ++k)
    if (loops[order[k]].shape.loop && !loops[order[k - 1]].shape.loop) {
      first = k;
      break;
    }
  CriticalPoint c;
  if (first == order.size()) return c;
  std::vector<double> qs, slope, slope_err, n0, n0_err;
  for (std::size_t k = first >= 2 ? first - 2 : 0; k < std::min(order.size(), first + 2); ++k) {
    const LoopShape& s = loops[order[k]].shape;
    qs.push_back(q[order[k]]);
    slope.push_back(s.steepest_slope);
    slope_err.push_back(std::max(s.steepest_slope_error, 1e-300));
    n0.push_back(s.steepest_n0);
    n0_err.push_back(1);  // unweighted: the inflection's own error is not known without a loop
  }
  const Line line = fit_line(qs, slope, slope_err);
  if (!(line.b < 0)) return c;  // the descent must steepen with q
  const double qc = -line.a / line.b;
  // The slope is linear in q only near q_c; where the sweep's q are farther out the line
  // misses them by more than their errors, and its own errors are scaled up by the
  // misfit (the Birge ratio sqrt(chi^2 / dof), when above 1).
  double chi2 = 0;
  for (std::size_t i = 0; i < qs.size(); ++i) chi2 += std::pow((slope[i] - line.a - line.b * qs[i]) / slope_err[i], 2);
  const double misfit = qs.size() > 2 ? std::max(1.0, chi2 / double(qs.size() - 2)) : 1.0;
  const double var_qc = misfit * (line.var_a + qc * qc * line.var_b + 2 * qc * line.cov) / (line.b * line.b);
  const Line where = fit_line(qs, n0, n0_err);
  // The density's own scatter about its line sets its error (its weights are arbitrary).
  double scatter = 0;
  for (std::size_t i = 0; i < qs.size(); ++i) scatter += std::pow(n0[i] - where.a - where.b * qs[i], 2);
  const double s2 = qs.size() > 2 ? scatter / (qs.size() - 2) : 0.0;
  const double nc = where.a + where.b * qc;
  const double var_nc =
      s2 * (where.var_a + qc * qc * where.var_b + 2 * qc * where.cov) + where.b * where.b * var_qc;
  c.bracketed = true;
  c.q_used = static_cast<int>(qs.size());
  c.q = {qc, std::sqrt(std::max(0.0, var_qc))};
  c.n0 = {nc, std::sqrt(std::max(0.0, var_nc))};
  return c;
}

}  // namespace shaker::analysis
