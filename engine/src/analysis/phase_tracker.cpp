#include "shaker/analysis/phase_tracker.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace shaker::analysis {

namespace {

// Bins two periodic intervals share.
std::size_t overlap(const Region& a, const Region& b, std::size_t n) {
  std::size_t shared = 0;
  for (std::size_t k = 0; k < a.bins; ++k) {
    const std::size_t i = (a.first + k) % n;
    const std::size_t offset = (i + n - b.first) % n;
    if (offset < b.bins) ++shared;
  }
  return shared;
}

// The displacement from x_old to x_new (both in [0, L)) the shorter way round.
double periodic_step(double x_old, double x_new, double length) {
  double d = x_new - x_old;
  d -= length * std::round(d / length);
  return d;
}

// How far past its edge, in bins, a bubble's front lies on one side (+1: towards larger
// x), looked for over the margin-trimmed near half of the dense region beside it (the
// far half is the next bubble's); none where no significant step down stands there.
std::optional<double> front_offset(std::span<const double> row, const std::vector<Region>& regions, std::size_t r,
                                   int side, const TrackerSettings& s) {
  const std::size_t n = row.size(), m = regions.size();
  const Region& bubble = regions[r];
  const Region& dense = regions[side > 0 ? (r + 1) % m : (r + m - 1) % m];
  const std::size_t half = dense.bins / 2;
  if (half <= s.front_margin_bins + 2 * s.smoothing_bins) return std::nullopt;
  std::vector<double> profile(half - s.front_margin_bins);
  for (std::size_t k = 0; k < profile.size(); ++k) {
    const std::size_t d = s.front_margin_bins + k;
    const std::size_t i = side > 0 ? (bubble.first + bubble.bins + d) % n : (bubble.first + n * (d / n + 1) - 1 - d) % n;
    profile[k] = row[i];
  }
  const auto step = fit_step(profile, s.smoothing_bins, double(s.smoothing_bins));
  if (!step || step->significance < front_significance) return std::nullopt;
  return double(s.front_margin_bins + step->at);
}

}  // namespace

double edge_speed(const TrackedRegion& region, double since) {
  double n = 0, st = 0, sw = 0;
  for (std::size_t i = 0; i < region.times.size(); ++i)
    if (region.times[i] >= since) n += 1, st += region.times[i], sw += region.right[i] - region.left[i];
  if (n < 2) return std::nan("");
  const double mt = st / n, mw = sw / n;
  double num = 0, den = 0;
  for (std::size_t i = 0; i < region.times.size(); ++i)
    if (region.times[i] >= since) {
      const double dt = region.times[i] - mt;
      num += dt * (region.right[i] - region.left[i] - mw), den += dt * dt;
    }
  return den > 0 ? 0.5 * num / den : std::nan("");
}

std::array<double, 2> side_front_speeds(const TrackedRegion& bubble, double min_span) {
  std::array<double, 2> speeds{std::nan(""), std::nan("")};
  for (int side = 0; side < 2; ++side) {
    const std::vector<double>* front = side == 0 ? &bubble.front_left : &bubble.front_right;
    std::vector<double> t, distance, half_width;
    std::size_t first = 0, last = 0;
    for (std::size_t i = 0; i < bubble.times.size(); ++i)
      if (std::isfinite((*front)[i])) {
        if (t.empty()) first = i;
        last = i;
        t.push_back(bubble.times[i]);
        distance.push_back(std::abs((*front)[i] - 0.5 * (bubble.left[i] + bubble.right[i])));
        half_width.push_back(0.5 * (bubble.right[i] - bubble.left[i]));
      }
    // A front runs through most rows of its time; a noisy row's odd step is no front.
    // It is sent out when the bubble nucleates, so it is seen from then on (within
    // `min_span`, while the layer widens past the smoothing).
    if (t.size() < 5 || t.back() - t.front() < min_span || 2 * t.size() < last - first + 1 ||
        t.front() > bubble.born + min_span)
      continue;
    // And it outruns the bubble's edge, the layer between them widening: a step that
    // stands or closes in is the edge of some other structure of the dense gas.
    const double speed = theil_sen_slope(t, distance);
    if (speed > theil_sen_slope(t, half_width)) speeds[std::size_t(side)] = speed;
  }
  return speeds;
}

double front_speed(const TrackedRegion& bubble, double min_span) {
  double sum = 0;
  int sides = 0;
  for (const double v : side_front_speeds(bubble, min_span))
    if (std::isfinite(v)) sum += v, ++sides;
  return sides > 0 ? sum / sides : std::nan("");
}

std::optional<DampedOscillation> size_oscillation(const TrackedRegion& bubble, double window) {
  // The fronts' era ends at the last entry by which most entries of the window before it
  // had a front: a noisy row's odd front after they met does not prolong it.
  std::size_t from = 0, begin = 0, with_front = 0;
  const auto has_front = [&](std::size_t i) {
    return std::isfinite(bubble.front_left[i]) || std::isfinite(bubble.front_right[i]);
  };
  for (std::size_t i = 0; i < bubble.times.size(); ++i) {
    with_front += has_front(i);
    while (bubble.times[begin] < bubble.times[i] - window) with_front -= has_front(begin++);
    if (has_front(i) && 2 * with_front >= i + 1 - begin) from = i + 1;
  }
  std::vector<double> t(bubble.times.begin() + std::ptrdiff_t(from), bubble.times.end()), width;
  for (std::size_t i = from; i < bubble.times.size(); ++i) width.push_back(bubble.right[i] - bubble.left[i]);
  const auto fit = fit_damped_oscillation(t, width);
  if (!fit || fit->explained < 0.5) return std::nullopt;
  return fit;
}

// Whether the region's centre has moved less than max_drift of its width since the entry
// `persistence` ago (centres unwrapped, as the edges are).
bool PhaseTracker::stands(const TrackedRegion& tr, double t) const {
  std::size_t k = 0;
  while (k + 1 < tr.times.size() && tr.times[k] < t - s_.persistence) ++k;
  const double drift = 0.5 * (tr.left.back() + tr.right.back() - tr.left[k] - tr.right[k]);
  return std::abs(drift) < s_.max_drift * tr.width();
}

void PhaseTracker::add(double t, std::span<const double> row, double threshold, const PhaseCores& cores,
                       double carried) {
  const std::size_t n = row.size();
  if (n == 0) return;
  if (bins_ != 0 && bins_ != n) add_uniform(t);  // another binning: start afresh
  bins_ = n;
  const double length = double(n) * s_.dx;
  const std::vector<Region> regions = find_regions(row, threshold, s_.min_bins, cores);
  if (regions.size() == 1) {  // one phase everywhere: the background, not a region
    add_uniform(t);
    bins_ = n;
    return;
  }
  // Each new region continues the living track of its kind it overlaps most; a track that
  // two regions overlap continues in the larger overlap (the other region is new: a split);
  // a track no region continues ends (it vanished, or merged into its neighbour's).
  std::vector<int> owner(regions.size(), -1);
  std::vector<std::size_t> best(regions.size(), 0);
  for (std::size_t r = 0; r < regions.size(); ++r)
    for (std::size_t k = 0; k < alive_.size(); ++k) {
      if (tracks_[alive_[k]].dilute != regions[r].dilute) continue;
      const std::size_t o = overlap(regions[r], last_regions_[k], n);
      if (o > best[r]) best[r] = o, owner[r] = int(k);
    }
  // One region per track: the largest overlap keeps it.
  for (std::size_t r = 0; r < regions.size(); ++r)
    for (std::size_t other = 0; other < regions.size(); ++other)
      if (other != r && owner[other] == owner[r] && owner[r] >= 0 &&
          (best[other] > best[r] || (best[other] == best[r] && other < r)))
        owner[r] = -1;
  std::vector<std::size_t> alive;
  std::vector<Region> last;
  std::vector<bool> continued(alive_.size(), false);
  for (std::size_t r = 0; r < regions.size(); ++r) {
    const Region& g = regions[r];
    const double left = double(g.first) * s_.dx, width = double(g.bins) * s_.dx;
    std::size_t index;
    if (owner[r] >= 0) {
      index = alive_[std::size_t(owner[r])];
      continued[std::size_t(owner[r])] = true;
      TrackedRegion& tr = tracks_[index];
      const double previous = std::fmod(tr.left.back(), length) + (tr.left.back() < 0 ? length : 0);
      const double new_left = tr.left.back() + periodic_step(previous, left, length);
      tr.left.push_back(new_left);
      tr.right.push_back(new_left + width);
    } else {
      index = tracks_.size();
      TrackedRegion tr;
      tr.id = next_id_++;
      tr.dilute = g.dilute;
      tr.born = t;
      tr.left.push_back(left);
      tr.right.push_back(left + width);
      tracks_.push_back(std::move(tr));
    }
    TrackedRegion& tr = tracks_[index];
    tr.times.push_back(t);
    tr.mean.push_back(g.mean);
    const double none = std::nan("");
    const auto left_front = g.dilute ? front_offset(row, regions, r, -1, s_) : std::nullopt;
    const auto right_front = g.dilute ? front_offset(row, regions, r, +1, s_) : std::nullopt;
    tr.front_left.push_back(left_front ? tr.left.back() - *left_front * s_.dx : none);
    tr.front_right.push_back(right_front ? tr.right.back() + *right_front * s_.dx : none);
    tr.carried.push_back(carried);
    tr.last_seen = t;
    tr.confirmed = tr.confirmed || (t - tr.born >= s_.persistence && stands(tr, t));
    alive.push_back(index);
    last.push_back(g);
  }
  for (std::size_t k = 0; k < alive_.size(); ++k)
    if (!continued[k]) tracks_[alive_[k]].alive = false;
  alive_ = std::move(alive);
  last_regions_ = std::move(last);
}

void PhaseTracker::add_uniform(double) {
  for (const std::size_t k : alive_) tracks_[k].alive = false;
  alive_.clear();
  last_regions_.clear();
}

void PhaseTracker::restore(State s) {
  auto require = [](bool ok, const std::string& what) {
    if (!ok) throw std::invalid_argument("phase tracker: " + what);
  };
  require(s.alive.size() == s.last_regions.size(), "alive and last_regions differ in length");
  for (std::size_t k = 0; k < s.alive.size(); ++k) {
    require(s.alive[k] < s.tracks.size(), "alive[" + std::to_string(k) + "] is not a track");
    require(s.last_regions[k].bins >= 1 && s.last_regions[k].bins <= s.bins && s.last_regions[k].first < s.bins,
            "last_regions[" + std::to_string(k) + "] does not fit the " + std::to_string(s.bins) + " bins");
  }
  for (std::size_t k = 0; k < s.tracks.size(); ++k) {
    const TrackedRegion& t = s.tracks[k];
    const std::size_t n = t.times.size();
    require(n >= 1 && t.left.size() == n && t.right.size() == n && t.mean.size() == n &&
                t.front_left.size() == n && t.front_right.size() == n && t.carried.size() == n,
            "track " + std::to_string(k) + " has histories of different lengths");
    require(t.id >= 1 && t.id < s.next_id, "track " + std::to_string(k) + " has id " + std::to_string(t.id));
    for (std::size_t i = 0; i < n; ++i)
      require(std::isfinite(t.times[i]) && std::isfinite(t.left[i]) && std::isfinite(t.right[i]) &&
                  std::isfinite(t.mean[i]) && t.right[i] >= t.left[i],
              "track " + std::to_string(k) + " holds a non-finite or inverted entry");
  }
  tracks_ = std::move(s.tracks);
  alive_ = std::move(s.alive);
  last_regions_ = std::move(s.last_regions);
  bins_ = s.bins;
  next_id_ = s.next_id;
}

std::size_t PhaseTracker::confirmed(bool dilute) const {
  std::size_t count = 0;
  for (const std::size_t k : alive_) count += tracks_[k].dilute == dilute && tracks_[k].confirmed;
  return count;
}

std::optional<double> PhaseTracker::first_confirmed_birth(bool dilute) const {
  std::optional<double> first;
  for (const TrackedRegion& tr : tracks_)
    if (tr.dilute == dilute && tr.confirmed && (!first || tr.born < *first)) first = tr.born;
  return first;
}

}  // namespace shaker::analysis
