#include "shaker/observe/phase_observer.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <optional>
#include <string>

#include "shaker/io/checkpoint.hpp"
#include "shaker/io/checkpoint_error.hpp"
#include "shaker/util/parallel.hpp"

namespace shaker {

namespace {

std::size_t odd_window(double length, double bin) {
  const std::size_t w = std::max<std::size_t>(1, std::size_t(std::llround(length / bin)));
  return w % 2 == 1 ? w : w + 1;
}

// Track heads are stored as rows of these six numbers.
constexpr std::size_t head_width = 6;

}  // namespace

analysis::TrackerSettings PhaseObserver::tracker_settings(double dx, std::size_t min_bins) const {
  const std::size_t window = odd_window(s_.smooth_x, dx);
  return {.dx = dx,
          .persistence = s_.persistence,
          .min_bins = min_bins,
          .front_margin_bins = window / 2 + 1,
          .smoothing_bins = window};
}

PhaseObserver::PhaseObserver(const PhaseSettings& s) : s_(s), tracker_({}) {
  for (const auto& [v, what] : {std::pair{s.bin_width, "bin width"}, {s.smooth_x, "smoothing length"},
                                {s.split_window, "split window"}, {s.min_width, "minimum width"}})
    if (!(std::isfinite(v) && v > 0))
      throw std::invalid_argument(std::string("phases: the ") + what + " must be positive");
  if (!(std::isfinite(s.smooth_t) && s.smooth_t >= 0) || !(std::isfinite(s.persistence) && s.persistence >= 0))
    throw std::invalid_argument("phases: the smoothing time and the persistence must not be negative");
}

std::size_t PhaseObserver::bins_for(double lx) const {
  return std::max<std::size_t>(1, std::size_t(std::llround(lx / s_.bin_width)));
}

double PhaseObserver::follow_flow(double t, double mean_flow) {
  // Trapezoids: exact for the uniform acceleration of a table tilted along x.
  if (started_) carried_ += 0.5 * (last_flow_ + mean_flow) * (t - last_time_);
  last_flow_ = mean_flow;
  return carried_;
}

void PhaseObserver::sample(const SampleView& v, RunOutput& out) {
  // Summed as the temperature observer sums its momentum_x (the same blocks), so that
  // shaker-phases, reading that series, follows the same flow.
  const double flow = reduce_blocks(
      v.vx.size(), 0.0,
      [&](std::size_t b, std::size_t e, double a) {
        for (std::size_t i = b; i < e; ++i) a += v.vx[i];
        return a;
      },
      [](double a, double b) { return a + b; });
  const double carried = follow_flow(v.ledger.time, v.vx.empty() ? 0.0 : flow / double(v.vx.size()));
  const std::size_t bins = bins_for(v.box.lx);
  const double width = v.box.lx / double(bins);
  std::vector<double> rho(bins, 0.0);
  for (std::size_t i = 0; i < v.vx.size(); ++i)
    rho[std::min(bins - 1, std::size_t(v.box.wrap_x(v.particles.x[i] - carried) / width))] += 1;
  for (double& r : rho) r /= width * v.box.ly;
  sample_row(v.ledger.time, v.box.lx, rho, out);
}

void PhaseObserver::sample_row(double t, double lx, std::span<const double> density, RunOutput& out) {
  const std::size_t bins = density.size();
  if (bins == 0) throw std::invalid_argument("phases: a row of rho(x) holds no bin");
  const double width = lx / double(bins);
  if (!started_)
    tracker_ = analysis::PhaseTracker(
        tracker_settings(width, std::max<std::size_t>(1, std::size_t(std::ceil(s_.min_width / width)))));
  const std::vector<double> rho = analysis::smooth_periodic(density, odd_window(s_.smooth_x, width));
  if (!started_ || smoothed_.size() != bins) {
    smoothed_ = rho;
  } else {
    const double a = s_.smooth_t > 0 ? 1 - std::exp(-(t - last_time_) / s_.smooth_t) : 1.0;
    for (std::size_t b = 0; b < bins; ++b) smoothed_[b] += a * (rho[b] - smoothed_[b]);
  }
  started_ = true;
  last_time_ = t;
  window_times_.push_back(t);
  window_rows_.push_back(smoothed_);
  while (window_times_.front() < t - s_.split_window) {
    window_times_.pop_front();
    window_rows_.pop_front();
  }
  std::vector<double> values;
  for (const auto& row : window_rows_) values.insert(values.end(), row.begin(), row.end());
  last_split_ = analysis::split_phases(values);
  const bool split_holds = analysis::keeps_two_phases(last_split_);
  two_phases_ = s_.threshold.has_value() || last_split_.bimodal || (two_phases_ && split_holds);
  const double threshold = s_.threshold.value_or(last_split_.threshold);
  // Hysteresis from the split's two phases, wherever it found them (also under a given
  // threshold); without them every run about the threshold counts.
  if (two_phases_)
    tracker_.add(t, smoothed_, threshold,
                 split_holds ? analysis::cores_of(last_split_, threshold) : analysis::PhaseCores{}, carried_);
  else
    tracker_.add_uniform(t);
  bubble_density_ = interior_density(true);
  dense_density_ = interior_density(false);
  const double nan = std::nan("");
  out.append("/phases/time", t);
  out.append("/phases/threshold", two_phases_ ? threshold : nan);
  out.append("/phases/separation", last_split_.separation);
  out.append("/phases/bubble_density", bubble_density_);
  out.append("/phases/dense_density", dense_density_);
  out.append("/phases/bubbles", double(tracker_.confirmed(true)));
  out.append("/phases/dense_regions", double(tracker_.confirmed(false)));
  out.append("/phases/carried", carried_);
}

void PhaseObserver::summarize(Summary& summary) const {
  // The first confirmed region of either kind: a bubble in a dense gas, a dense region in
  // a dilute one (with periodic x the other phase's region is born with it).
  std::optional<double> born = tracker_.first_confirmed_birth(true);
  if (const auto dense = tracker_.first_confirmed_birth(false); dense && (!born || *dense < *born)) born = dense;
  if (born)
    summary.add("nucleation time", *born);
  else
    summary.add("nucleation time", "none (no region lasted " + format_persistence() + " standing)");
  summary.add("bubbles", double(tracker_.confirmed(true)));
  summary.add("dense regions", double(tracker_.confirmed(false)));
  summary.add("bubble density", bubble_density_);
  summary.add("dense density", dense_density_);
  // The edges of the living confirmed bubbles over the last split window, width-weighted.
  double speed = 0, weight = 0;
  for (const std::size_t k : tracker_.current_tracks()) {
    const analysis::TrackedRegion& t = tracker_.tracks()[k];
    if (!t.dilute || !t.confirmed) continue;
    const double v = analysis::edge_speed(t, last_time_ - s_.split_window);
    if (std::isfinite(v)) speed += v * t.width(), weight += t.width();
  }
  summary.add("bubble edge speed", weight > 0 ? speed / weight : std::nan(""));
  // The nucleated bubble's fronts and, once they have met, its size's oscillation.
  const analysis::TrackedRegion* first = nullptr;
  for (const analysis::TrackedRegion& t : tracker_.tracks())
    if (t.dilute && t.confirmed && (!first || t.born < first->born)) first = &t;
  const double nan = std::nan("");
  summary.add("front speed", first ? analysis::front_speed(*first, s_.persistence) : nan);
  const auto oscillation = first ? analysis::size_oscillation(*first, s_.persistence) : std::nullopt;
  summary.add("size oscillation period", oscillation ? oscillation->period : nan);
  summary.add("size oscillation damping time", oscillation ? oscillation->damping_time : nan);
}

void PhaseObserver::write(RunOutput& out) const {
  std::vector<double> id, dilute, born, last_seen, front_speed_left, front_speed_right, region, time, left, right,
      mean, front_left, front_right, carried;
  for (const analysis::TrackedRegion& t : tracker_.tracks()) {
    if (!t.confirmed) continue;
    id.push_back(t.id), dilute.push_back(t.dilute), born.push_back(t.born), last_seen.push_back(t.last_seen);
    const std::array<double, 2> fronts = analysis::side_front_speeds(t, s_.persistence);
    front_speed_left.push_back(fronts[0]), front_speed_right.push_back(fronts[1]);
    region.insert(region.end(), t.times.size(), double(t.id));
    time.insert(time.end(), t.times.begin(), t.times.end());
    left.insert(left.end(), t.left.begin(), t.left.end());
    right.insert(right.end(), t.right.begin(), t.right.end());
    mean.insert(mean.end(), t.mean.begin(), t.mean.end());
    front_left.insert(front_left.end(), t.front_left.begin(), t.front_left.end());
    front_right.insert(front_right.end(), t.front_right.begin(), t.front_right.end());
    carried.insert(carried.end(), t.carried.begin(), t.carried.end());
  }
  h5::Handle g = out.group("/phases/regions");
  for (const auto& [name, values] : {std::pair{"id", &id}, {"dilute", &dilute}, {"born", &born},
                                     {"last_seen", &last_seen},
                                     {"front_speed_left", &front_speed_left}, {"front_speed_right", &front_speed_right},
                                     {"history_region", &region}, {"history_time", &time},
                                     {"history_left", &left}, {"history_right", &right}, {"history_mean", &mean},
                                     {"history_front_left", &front_left}, {"history_front_right", &front_right},
                                     {"history_carried", &carried}})
    h5::write_array(g.get(), name, *values);
}

double PhaseObserver::interior_density(bool dilute) const {
  const std::size_t n = smoothed_.size();
  const std::size_t margin = n == 0 ? 0 : tracker_.settings().front_margin_bins;
  double sum = 0, bins = 0;
  const auto& regions = tracker_.current_regions();
  const auto& tracks = tracker_.current_tracks();
  for (std::size_t k = 0; k < regions.size(); ++k) {
    const analysis::Region& r = regions[k];
    if (r.dilute != dilute || !tracker_.tracks()[tracks[k]].confirmed || r.bins <= 2 * margin) continue;
    for (std::size_t b = margin; b < r.bins - margin; ++b) sum += smoothed_[(r.first + b) % n], bins += 1;
  }
  return bins > 0 ? sum / bins : std::nan("");
}

std::string PhaseObserver::format_persistence() const {
  char text[32];
  std::snprintf(text, sizeof text, "%g", s_.persistence);
  return text;
}

void PhaseObserver::save(hid_t g) const {
  h5::set_attribute(g, "last_time", last_time_);
  h5::set_attribute(g, "carried", carried_);
  h5::set_attribute(g, "last_flow", last_flow_);
  h5::set_attribute(g, "started", std::int64_t(started_));
  h5::set_attribute(g, "two_phases", std::int64_t(two_phases_));
  h5::set_attribute(g, "bubble_density", bubble_density_);
  h5::set_attribute(g, "dense_density", dense_density_);
  h5::write_array(g, "split", std::vector<double>{last_split_.threshold, last_split_.low_mean, last_split_.high_mean,
                                                  last_split_.low_weight, last_split_.separation,
                                                  double(last_split_.bimodal)});
  h5::write_array(g, "smoothed", smoothed_);
  h5::write_array(g, "window_times", std::vector<double>(window_times_.begin(), window_times_.end()));
  std::vector<double> rows;
  for (const auto& r : window_rows_) rows.insert(rows.end(), r.begin(), r.end());
  h5::write_array(g, "window_rows", rows);
  const analysis::TrackerSettings& ts = tracker_.settings();
  h5::set_attribute(g, "dx", ts.dx);
  h5::set_attribute(g, "min_bins", std::int64_t(ts.min_bins));
  const analysis::PhaseTracker::State st = tracker_.state();
  h5::set_attribute(g, "bins", std::int64_t(st.bins));
  h5::set_attribute(g, "next_id", std::int64_t(st.next_id));
  std::vector<double> head, times, left, right, mean, front_left, front_right, carried;
  std::vector<std::uint64_t> offsets{0};
  for (const auto& t : st.tracks) {
    head.insert(head.end(),
                {double(t.id), double(t.dilute), t.born, t.last_seen, double(t.alive), double(t.confirmed)});
    times.insert(times.end(), t.times.begin(), t.times.end());
    left.insert(left.end(), t.left.begin(), t.left.end());
    right.insert(right.end(), t.right.begin(), t.right.end());
    mean.insert(mean.end(), t.mean.begin(), t.mean.end());
    front_left.insert(front_left.end(), t.front_left.begin(), t.front_left.end());
    front_right.insert(front_right.end(), t.front_right.begin(), t.front_right.end());
    carried.insert(carried.end(), t.carried.begin(), t.carried.end());
    offsets.push_back(times.size());
  }
  h5::write_array(g, "track_head", head);
  h5::write_array(g, "track_offsets", offsets);
  h5::write_array(g, "track_times", times);
  h5::write_array(g, "track_left", left);
  h5::write_array(g, "track_right", right);
  h5::write_array(g, "track_mean", mean);
  h5::write_array(g, "track_front_left", front_left);
  h5::write_array(g, "track_front_right", front_right);
  h5::write_array(g, "track_carried", carried);
  h5::write_array(g, "alive", std::vector<std::uint64_t>(st.alive.begin(), st.alive.end()));
  std::vector<double> last;
  for (const auto& r : st.last_regions)
    last.insert(last.end(), {double(r.first), double(r.bins), double(r.dilute), r.mean});
  h5::write_array(g, "last_regions", last);
}

void PhaseObserver::load(hid_t g, RunOutput&) {
  read_checked(g, [&] {
    last_time_ = h5::read_double_attribute(g, "last_time");
    // A checkpoint from before the flow was followed: the gas had not moved.
    carried_ = h5::has_attribute(g, "carried") ? h5::read_double_attribute(g, "carried") : 0.0;
    last_flow_ = h5::has_attribute(g, "last_flow") ? h5::read_double_attribute(g, "last_flow") : 0.0;
    started_ = read_count_attribute(g, "started") != 0;
    two_phases_ = read_count_attribute(g, "two_phases") != 0;
    bubble_density_ = h5::read_double_attribute(g, "bubble_density");
    dense_density_ = h5::read_double_attribute(g, "dense_density");
    const std::vector<double> split = h5::read_doubles(g, "split", 6);
    last_split_ = {split[0], split[1], split[2], split[3], split[4], split[5] != 0};
    smoothed_ = h5::read_doubles(g, "smoothed");
    const std::vector<double> wt = h5::read_doubles(g, "window_times");
    const std::vector<double> rows = h5::read_doubles(g, "window_rows");
    const std::size_t width = smoothed_.size();
    if (rows.size() != wt.size() * width) throw std::runtime_error("window_rows does not hold a row per window time");
    window_times_.assign(wt.begin(), wt.end());
    window_rows_.clear();
    for (std::size_t k = 0; k < wt.size(); ++k)
      window_rows_.emplace_back(rows.begin() + std::ptrdiff_t(k * width),
                                rows.begin() + std::ptrdiff_t((k + 1) * width));
    const double dx = h5::read_double_attribute(g, "dx");
    if (!(std::isfinite(dx) && dx > 0)) throw std::runtime_error("dx " + std::to_string(dx) + " is not positive");
    tracker_ = analysis::PhaseTracker(tracker_settings(dx, std::size_t(read_count_attribute(g, "min_bins"))));
    analysis::PhaseTracker::State st;
    st.bins = read_count_attribute(g, "bins");
    st.next_id = int(read_count_attribute(g, "next_id"));
    const std::vector<double> head = h5::read_doubles(g, "track_head");
    const std::vector<std::uint64_t> offsets = h5::read_uint64s(g, "track_offsets");
    const std::vector<double> times = h5::read_doubles(g, "track_times"), left = h5::read_doubles(g, "track_left"),
                              right = h5::read_doubles(g, "track_right"), mean = h5::read_doubles(g, "track_mean");
    // A checkpoint from before fronts were followed holds none: no front was seen.
    const auto or_else = [&](const char* name, double otherwise) {
      return h5::exists(g, name) ? h5::read_doubles(g, name) : std::vector<double>(times.size(), otherwise);
    };
    const std::vector<double> front_left = or_else("track_front_left", std::nan("")),
                              front_right = or_else("track_front_right", std::nan("")),
                              carried = or_else("track_carried", 0.0);
    const std::size_t n = head.size() / head_width;
    if (head.size() != head_width * n || offsets.size() != n + 1 || offsets.front() != 0 ||
        offsets.back() != times.size() || left.size() != times.size() || right.size() != times.size() ||
        mean.size() != times.size() || front_left.size() != times.size() || front_right.size() != times.size() ||
        carried.size() != times.size())
      throw std::runtime_error("the tracks' arrays do not fit together");
    for (std::size_t k = 0; k < n; ++k) {
      if (offsets[k + 1] < offsets[k]) throw std::runtime_error("track_offsets is not nondecreasing");
      const double* h = &head[head_width * k];
      analysis::TrackedRegion t;
      t.id = int(h[0]);
      t.dilute = h[1] != 0;
      t.born = h[2];
      t.last_seen = h[3];
      t.alive = h[4] != 0;
      t.confirmed = h[5] != 0;
      const auto from = std::ptrdiff_t(offsets[k]), to = std::ptrdiff_t(offsets[k + 1]);
      t.times.assign(times.begin() + from, times.begin() + to);
      t.left.assign(left.begin() + from, left.begin() + to);
      t.right.assign(right.begin() + from, right.begin() + to);
      t.mean.assign(mean.begin() + from, mean.begin() + to);
      t.front_left.assign(front_left.begin() + from, front_left.begin() + to);
      t.front_right.assign(front_right.begin() + from, front_right.begin() + to);
      t.carried.assign(carried.begin() + from, carried.begin() + to);
      st.tracks.push_back(std::move(t));
    }
    for (const std::uint64_t a : h5::read_uint64s(g, "alive")) st.alive.push_back(std::size_t(a));
    const std::vector<double> last = h5::read_doubles(g, "last_regions");
    if (last.size() % 4 != 0) throw std::runtime_error("last_regions is not in fours");
    for (std::size_t k = 0; k < last.size(); k += 4) {
      if (!(last[k] >= 0 && last[k + 1] >= 1)) throw std::runtime_error("last_regions holds a negative bin");
      st.last_regions.push_back({std::size_t(last[k]), std::size_t(last[k + 1]), last[k + 2] != 0, last[k + 3]});
    }
    tracker_.restore(std::move(st));
  });
}

}  // namespace shaker
