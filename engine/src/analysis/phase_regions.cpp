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
  // Both steps work on a histogram of `candidates + 1` classes between the extremes: the
  // cost is the values' once, then the classes' per step, however many values a window
  // of rows holds.
  const std::size_t classes = candidates + 1;
  const double step = (hi - lo) / double(classes);
  std::vector<double> count(classes, 0.0), centre(classes);
  for (std::size_t c = 0; c < classes; ++c) centre[c] = lo + (double(c) + 0.5) * step;
  for (const double v : values) count[std::min(classes - 1, std::size_t((v - lo) / step))] += 1;
  const double n = double(values.size());
  // Otsu: the cut between classes that maximizes the variance between the two sides.
  double below = 0, below_sum = 0, total_sum = 0;
  for (std::size_t c = 0; c < classes; ++c) total_sum += count[c] * centre[c];
  double best_between = -1;
  std::size_t split = 1;
  for (std::size_t c = 1; c < classes; ++c) {
    below += count[c - 1], below_sum += count[c - 1] * centre[c - 1];
    if (below == 0 || below == n) continue;
    const double m0 = below_sum / below, m1 = (total_sum - below_sum) / (n - below);
    const double between = below * (n - below) * (m0 - m1) * (m0 - m1);
    if (between > best_between) best_between = between, split = c;
  }
  best.threshold = lo + double(split) * step;
  // The mixture, by expectation-maximization from Otsu's two sides.
  struct Component {
    double weight, mean, variance;
  };
  auto moments = [&](std::size_t a, std::size_t b) {
    double w = 0, m = 0, v = 0;
    for (std::size_t c = a; c < b; ++c) w += count[c], m += count[c] * centre[c];
    m /= std::max(w, 1.0);
    for (std::size_t c = a; c < b; ++c) v += count[c] * (centre[c] - m) * (centre[c] - m);
    return Component{w / n, m, v / std::max(w, 1.0)};
  };
  Component comp[2] = {moments(0, split), moments(split, classes)};
  const double floor = step * step;  // no component narrower than a class
  for (Component& k : comp) k.variance = std::max(k.variance, floor);
  std::vector<double> r(classes);
  for (int iteration = 0; iteration < 500; ++iteration) {
    for (std::size_t c = 0; c < classes; ++c) {
      double p[2];
      for (int k = 0; k < 2; ++k)
        p[k] = comp[k].weight / std::sqrt(comp[k].variance) *
               std::exp(-0.5 * (centre[c] - comp[k].mean) * (centre[c] - comp[k].mean) / comp[k].variance);
      r[c] = p[0] + p[1] > 0 ? p[0] / (p[0] + p[1]) : (c < split ? 1.0 : 0.0);
    }
    Component next[2];
    double change = 0;
    for (int k = 0; k < 2; ++k) {
      double w = 0, m = 0, v = 0;
      for (std::size_t c = 0; c < classes; ++c) w += count[c] * (k == 0 ? r[c] : 1 - r[c]);
      if (w <= 0) break;
      for (std::size_t c = 0; c < classes; ++c) m += count[c] * (k == 0 ? r[c] : 1 - r[c]) * centre[c] / w;
      for (std::size_t c = 0; c < classes; ++c)
        v += count[c] * (k == 0 ? r[c] : 1 - r[c]) * (centre[c] - m) * (centre[c] - m) / w;
      next[k] = {w / n, m, std::max(v, floor)};
      change = std::max(change, std::abs(next[k].mean - comp[k].mean) / (hi - lo));
    }
    if (!(next[0].weight > 0 && next[1].weight > 0)) break;
    comp[0] = next[0], comp[1] = next[1];
    if (change < 1e-10) break;
  }
  if (comp[0].mean > comp[1].mean) std::swap(comp[0], comp[1]);
  best.low_mean = comp[0].mean, best.high_mean = comp[1].mean, best.low_weight = comp[0].weight;
  best.separation =
      std::sqrt(2.0) * (comp[1].mean - comp[0].mean) / std::sqrt(comp[0].variance + comp[1].variance);
  best.bimodal = best.separation > 2 && std::min(comp[0].weight, comp[1].weight) >= 0.05;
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

PhaseCores cores_of(const PhaseSplit& split, double threshold) {
  return {.dilute_below = 0.5 * (threshold + split.low_mean), .dense_above = 0.5 * (threshold + split.high_mean)};
}

bool keeps_two_phases(const PhaseSplit& split) {
  return split.separation > 1.5 && std::min(split.low_weight, 1 - split.low_weight) >= 0.05;
}

std::vector<Region> find_regions(std::span<const double> row, double threshold, std::size_t min_bins,
                                 const PhaseCores& cores) {
  const std::size_t n = row.size();
  if (n == 0) return {};
  std::vector<bool> dilute(n);
  for (std::size_t i = 0; i < n; ++i) dilute[i] = row[i] < threshold;
  // The shortest run under min_bins, or without a core, is an excursion inside its
  // neighbours (which are on the other side): give it to them, and again, until every run
  // is long and deep enough. The shortest first, so that a narrow gap inside a wide
  // region closes before the region itself could be judged narrow.
  const auto reaches_core = [&](const Region& r) {
    for (std::size_t k = 0; k < r.bins; ++k) {
      const double v = row[(r.first + k) % n];
      if (r.dilute ? v < cores.dilute_below : v > cores.dense_above) return true;
    }
    return false;
  };
  std::vector<Region> runs = periodic_runs(dilute);
  while (runs.size() > 1) {
    const Region* weakest = nullptr;
    for (const Region& r : runs)
      if ((r.bins < min_bins || !reaches_core(r)) &&
          (!weakest || r.bins < weakest->bins || (r.bins == weakest->bins && r.first < weakest->first)))
        weakest = &r;
    if (!weakest) break;
    for (std::size_t k = 0; k < weakest->bins; ++k) dilute[(weakest->first + k) % n] = !weakest->dilute;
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
