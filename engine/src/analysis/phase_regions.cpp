#include "shaker/analysis/phase_regions.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace shaker::analysis {

std::vector<double> smooth_periodic(std::span<const double> row, std::size_t window) {
  const std::size_t n = row.size();
  if (window % 2 == 0) throw std::invalid_argument("smooth_periodic: window " + std::to_string(window) + " is even");
  if (n == 0 || window <= 1) return {row.begin(), row.end()};
  const std::size_t half = std::min(window / 2, (n - 1) / 2);
  std::vector<double> out(n);
  // Each mean summed afresh: no running sum whose round-off would depend on the start.
  for (std::size_t i = 0; i < n; ++i) {
    double sum = 0;
    for (std::size_t k = 0; k < 2 * half + 1; ++k) sum += row[(i + n - half + k) % n];
    out[i] = sum / double(2 * half + 1);
  }
  return out;
}

PhaseSplit split_phases(std::span<const double> values, std::size_t candidates) {
  PhaseSplit best;
  if (values.size() < 2 || candidates < 1) return best;
  const auto [lo_it, hi_it] = std::minmax_element(values.begin(), values.end());
  const double lo = *lo_it, hi = *hi_it;
  if (!(hi > lo)) {
    best.threshold = best.low_mean = best.high_mean = lo;
    return best;
  }
  std::vector<double> sorted(values.begin(), values.end());
  std::sort(sorted.begin(), sorted.end());
  const std::size_t n = sorted.size();
  std::vector<double> prefix(n + 1, 0.0);
  for (std::size_t i = 0; i < n; ++i) prefix[i + 1] = prefix[i] + sorted[i];
  double best_between = -1;
  std::size_t split = 0;
  for (std::size_t c = 1; c <= candidates; ++c) {
    const double cut = lo + (hi - lo) * double(c) / double(candidates + 1);
    const std::size_t k = std::size_t(std::lower_bound(sorted.begin(), sorted.end(), cut) - sorted.begin());
    if (k == 0 || k == n) continue;
    const double w0 = double(k) / double(n);
    const double m0 = prefix[k] / double(k), m1 = (prefix[n] - prefix[k]) / double(n - k);
    const double between = w0 * (1 - w0) * (m0 - m1) * (m0 - m1);
    if (between > best_between) best_between = between, best.threshold = cut, split = k;
  }
  // The mixture, by expectation-maximization from Otsu's classes.
  struct Component {
    double weight, mean, variance;
  };
  auto moments = [&](std::size_t a, std::size_t b) {
    double m = 0, v = 0;
    for (std::size_t i = a; i < b; ++i) m += sorted[i] / double(b - a);
    for (std::size_t i = a; i < b; ++i) v += (sorted[i] - m) * (sorted[i] - m) / double(b - a);
    return Component{double(b - a) / double(n), m, v};
  };
  Component c[2] = {moments(0, split), moments(split, n)};
  const double floor = 1e-6 * (hi - lo) * (hi - lo);  // no component collapses onto one value
  for (Component& k : c) k.variance = std::max(k.variance, floor);
  std::vector<double> r(n);
  for (int iteration = 0; iteration < 500; ++iteration) {
    for (std::size_t i = 0; i < n; ++i) {
      double p[2];
      for (int k = 0; k < 2; ++k)
        p[k] = c[k].weight / std::sqrt(c[k].variance) *
               std::exp(-0.5 * (sorted[i] - c[k].mean) * (sorted[i] - c[k].mean) / c[k].variance);
      r[i] = p[0] + p[1] > 0 ? p[0] / (p[0] + p[1]) : (sorted[i] < best.threshold ? 1.0 : 0.0);
    }
    Component next[2];
    double change = 0;
    for (int k = 0; k < 2; ++k) {
      double w = 0, m = 0, v = 0;
      for (std::size_t i = 0; i < n; ++i) w += k == 0 ? r[i] : 1 - r[i];
      if (w <= 0) break;
      for (std::size_t i = 0; i < n; ++i) m += (k == 0 ? r[i] : 1 - r[i]) * sorted[i] / w;
      for (std::size_t i = 0; i < n; ++i) v += (k == 0 ? r[i] : 1 - r[i]) * (sorted[i] - m) * (sorted[i] - m) / w;
      next[k] = {w / double(n), m, std::max(v, floor)};
      change = std::max(change, std::abs(next[k].mean - c[k].mean) / (hi - lo));
    }
    if (!(next[0].weight > 0 && next[1].weight > 0)) break;
    c[0] = next[0], c[1] = next[1];
    if (change < 1e-10) break;
  }
  if (c[0].mean > c[1].mean) std::swap(c[0], c[1]);
  best.low_mean = c[0].mean, best.high_mean = c[1].mean, best.low_weight = c[0].weight;
  best.separation = std::sqrt(2.0) * (c[1].mean - c[0].mean) / std::sqrt(c[0].variance + c[1].variance);
  best.bimodal = best.separation > 2 && std::min(c[0].weight, c[1].weight) >= 0.05;
  return best;
}

namespace {

// The maximal periodic runs of one side, starting at the first change of side after bin
// 0 (a single run when there is none).
std::vector<Region> periodic_runs(const std::vector<bool>& dilute) {
  const std::size_t n = dilute.size();
  std::size_t start = 0;
  while (start < n && dilute[start] == dilute[(start + n - 1) % n]) ++start;
  if (start == n) return {{0, n, dilute[0], 0}};
  std::vector<Region> runs;
  for (std::size_t done = 0; done < n;) {
    const std::size_t first = (start + done) % n;
    std::size_t length = 1;
    while (done + length < n && dilute[(first + length) % n] == dilute[first]) ++length;
    runs.push_back({first, length, dilute[first], 0});
    done += length;
  }
  return runs;
}

}  // namespace

std::vector<Region> find_regions(std::span<const double> row, double threshold, std::size_t min_bins) {
  const std::size_t n = row.size();
  if (n == 0) return {};
  std::vector<bool> dilute(n);
  for (std::size_t i = 0; i < n; ++i) dilute[i] = row[i] < threshold;
  // The shortest run under min_bins is an excursion inside its neighbours (which are on
  // the other side): give it to them, and again, until every run is long enough. The
  // shortest first, so that a narrow gap inside a wide region closes before the region
  // itself could be judged narrow.
  std::vector<Region> runs = periodic_runs(dilute);
  while (runs.size() > 1) {
    const auto shortest = std::min_element(runs.begin(), runs.end(), [](const Region& a, const Region& b) {
      return a.bins < b.bins || (a.bins == b.bins && a.first < b.first);
    });
    if (shortest->bins >= min_bins) break;
    for (std::size_t k = 0; k < shortest->bins; ++k) dilute[(shortest->first + k) % n] = !shortest->dilute;
    runs = periodic_runs(dilute);
  }
  for (Region& r : runs) {
    double sum = 0;
    for (std::size_t k = 0; k < r.bins; ++k) sum += row[(r.first + k) % n];
    r.mean = sum / double(r.bins);
  }
  // The run that covers bin 0 first.
  const auto zero = std::find_if(runs.begin(), runs.end(),
                                 [n](const Region& r) { return r.first == 0 || r.first + r.bins > n; });
  std::rotate(runs.begin(), zero, runs.end());
  return runs;
}

}  // namespace shaker::analysis
