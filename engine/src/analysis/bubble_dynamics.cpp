#include "shaker/analysis/bubble_dynamics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <vector>

namespace shaker::analysis {

std::optional<Step> fit_step(std::span<const double> profile, std::size_t min_bins, double correlation) {
  const std::size_t n = profile.size();
  min_bins = std::max<std::size_t>(min_bins, 1);
  if (n < 2 * min_bins || n < 3) return std::nullopt;
  std::vector<double> sum(n + 1, 0.0);
  double sum_sq = 0;
  for (std::size_t i = 0; i < n; ++i) sum[i + 1] = sum[i] + profile[i], sum_sq += profile[i] * profile[i];
  const double total_ss = sum_sq - sum[n] * sum[n] / double(n);
  // Splitting into two levels lowers the squared residuals by k (n - k) / n (m1 - m2)^2.
  std::optional<Step> best;
  double best_gain = -1;
  for (std::size_t k = min_bins; k + min_bins <= n; ++k) {
    const double inner = sum[k] / double(k), outer = (sum[n] - sum[k]) / double(n - k);
    if (!(inner > outer)) continue;
    const double gain = double(k) * double(n - k) / double(n) * (inner - outer) * (inner - outer);
    if (gain > best_gain) best_gain = gain, best = Step{k, inner, outer, 0};
  }
  if (!best) return std::nullopt;
  const double residual = std::max(0.0, total_ss - best_gain) / double(n - 2);
  const double error =
      std::sqrt(residual * std::max(1.0, correlation) * (1 / double(best->at) + 1 / double(n - best->at)));
  best->significance = error > 0 ? (best->inner - best->outer) / error : std::numeric_limits<double>::infinity();
  return best;
}

double theil_sen_slope(std::span<const double> x, std::span<const double> y) {
  std::vector<double> slopes;
  const std::size_t n = std::min(x.size(), y.size());
  // Every pair costs memory: past theil_sen_points, every stride-th point.
  const std::size_t stride = (n + theil_sen_points - 1) / theil_sen_points;
  for (std::size_t i = 0; i < n; i += stride)
    for (std::size_t j = i + stride; j < n; j += stride)
      if (x[j] != x[i]) slopes.push_back((y[j] - y[i]) / (x[j] - x[i]));
  if (slopes.empty()) return std::nan("");
  const std::size_t m = slopes.size() / 2;
  std::nth_element(slopes.begin(), slopes.begin() + std::ptrdiff_t(m), slopes.end());
  if (slopes.size() % 2 == 1) return slopes[m];
  const double upper = slopes[m];
  return 0.5 * (upper + *std::max_element(slopes.begin(), slopes.begin() + std::ptrdiff_t(m)));
}

std::optional<DampedOscillation> fit_damped_oscillation(std::span<const double> t_all, std::span<const double> y_all) {
  // The grid costs 16400 passes over the points: past oscillation_points, every
  // stride-th point.
  const std::size_t all = std::min(t_all.size(), y_all.size());
  const std::size_t stride = std::max<std::size_t>(1, (all + oscillation_points - 1) / oscillation_points);
  std::vector<double> t, y;
  for (std::size_t i = 0; i < all; i += stride) t.push_back(t_all[i]), y.push_back(y_all[i]);
  const std::size_t n = t.size();
  if (n < 12) return std::nullopt;
  const double t0 = t[0], span = t[n - 1] - t[0];
  if (!(span > 0)) return std::nullopt;
  // The linear trend, removed first.
  double mt = 0, my = 0;
  for (std::size_t i = 0; i < n; ++i) mt += t[i], my += y[i];
  mt /= double(n), my /= double(n);
  double stt = 0, sty = 0;
  for (std::size_t i = 0; i < n; ++i) stt += (t[i] - mt) * (t[i] - mt), sty += (t[i] - mt) * (y[i] - my);
  const double slope = sty / stt;
  std::vector<double> r(n);
  double total = 0;
  for (std::size_t i = 0; i < n; ++i) r[i] = y[i] - my - slope * (t[i] - mt), total += r[i] * r[i];
  if (!(total > 0)) return std::nullopt;

  const double shortest = 4 * span / double(n - 1), longest = span / 3;
  if (!(longest > shortest)) return std::nullopt;
  constexpr int periods = 400, rates = 41;
  std::optional<DampedOscillation> best;
  double best_residual = total;
  for (int p = 0; p < periods; ++p) {
    const double period = shortest * std::pow(longest / shortest, double(p) / (periods - 1));
    const double omega = 2 * std::numbers::pi / period;
    for (int g = 0; g < rates; ++g) {
      const double rate = 3.0 / span * double(g) / (rates - 1);
      // Least squares of r on e^{-rate s} (alpha cos(omega s) + beta sin(omega s)).
      double cc = 0, ss = 0, cs = 0, cr = 0, sr = 0;
      for (std::size_t i = 0; i < n; ++i) {
        const double s = t[i] - t0, e = std::exp(-rate * s);
        const double c = e * std::cos(omega * s), si = e * std::sin(omega * s);
        cc += c * c, ss += si * si, cs += c * si, cr += c * r[i], sr += si * r[i];
      }
      const double det = cc * ss - cs * cs;
      if (!(det > 0)) continue;
      const double alpha = (cr * ss - sr * cs) / det, beta = (sr * cc - cr * cs) / det;
      const double residual = total - (alpha * cr + beta * sr);
      if (residual < best_residual) {
        best_residual = residual;
        best = DampedOscillation{period, rate > 0 ? 1 / rate : std::numeric_limits<double>::infinity(),
                                 std::hypot(alpha, beta), 1 - residual / total};
      }
    }
  }
  return best;
}

}  // namespace shaker::analysis
