// Phase regions followed in time (analysis/phase_tracker.hpp): a bubble keeps its
// identity as it moves across the seam, its unwrapped edges give its speed; a light patch
// shorter than the persistence time is never a bubble; two bubbles that merge leave one;
// a uniform row has no region; a patch carried along by the gas is none either.
#include <doctest/doctest.h>

#include <cmath>
#include <vector>

#include "shaker/analysis/phase_tracker.hpp"

using namespace shaker::analysis;

namespace {

// A dense row (0.2) of `bins` bins with dilute stretches [a, a + w) (periodic) at 0.05.
std::vector<double> row_with(std::size_t bins, const std::vector<std::pair<long, long>>& bubbles) {
  std::vector<double> row(bins, 0.2);
  for (const auto& [a, w] : bubbles)
    for (long k = 0; k < w; ++k) row[std::size_t(((a + k) % long(bins) + long(bins)) % long(bins))] = 0.05;
  return row;
}

}  // namespace

TEST_CASE("a bubble moving across the seam is one region, and its edges give its speed") {
  PhaseTracker tracker({.dx = 2, .persistence = 50, .min_bins = 3});
  // 100 bins of width 2 (L = 200); a bubble of 20 bins moving one bin (2 length units) per
  // 10 time units, from bin 70 across the seam to bin 130 = bin 30.
  for (int step = 0; step <= 60; ++step) tracker.add(10.0 * step, row_with(100, {{70 + step, 20}}), 0.12);
  std::vector<const TrackedRegion*> bubbles;
  for (const TrackedRegion& t : tracker.tracks())
    if (t.dilute) bubbles.push_back(&t);
  REQUIRE(bubbles.size() == 1);
  const TrackedRegion& b = *bubbles[0];
  CHECK(b.alive);
  CHECK(b.confirmed);
  CHECK(b.born == 0);
  CHECK(b.left.front() == doctest::Approx(140));
  CHECK(b.left.back() == doctest::Approx(260));  // unwrapped: 140 + 60 x 2
  CHECK(b.width() == doctest::Approx(40));
  CHECK((b.left.back() - b.left.front()) / (b.times.back() - b.times.front()) == doctest::Approx(0.2));
  CHECK(tracker.confirmed(true) == 1);
  CHECK(tracker.first_confirmed_birth(true) == doctest::Approx(0));
}

TEST_CASE("a growing bubble's edges move apart at the speed they were given") {
  PhaseTracker tracker({.dx = 1, .persistence = 0, .min_bins = 3});
  // Edges moving out one bin per 2 time units each: 0.5 per time unit.
  for (int step = 0; step <= 40; ++step) tracker.add(2.0 * step, row_with(400, {{200 - step, 20 + 2 * step}}), 0.12);
  const TrackedRegion* bubble = nullptr;
  for (const TrackedRegion& t : tracker.tracks())
    if (t.dilute) bubble = &t;
  REQUIRE(bubble != nullptr);
  CHECK(edge_speed(*bubble, 0) == doctest::Approx(0.5));
  CHECK(edge_speed(*bubble, 60) == doctest::Approx(0.5));
  CHECK(std::isnan(edge_speed(*bubble, 80)));  // one entry left
}

TEST_CASE("a light patch shorter than the persistence time is no bubble; a lasting one is, from its birth") {
  PhaseTracker tracker({.dx = 1, .persistence = 100, .min_bins = 3});
  double t = 0;
  for (int step = 0; step < 5; ++step, t += 10) tracker.add(t, row_with(200, {{20, 10}}), 0.12);  // 40 time units
  for (int step = 0; step < 5; ++step, t += 10) tracker.add(t, row_with(200, {}), 0.12);
  CHECK(!tracker.first_confirmed_birth(true));
  const double born = t;
  for (int step = 0; step < 20; ++step, t += 10) tracker.add(t, row_with(200, {{120, 30}}), 0.12);
  CHECK(tracker.confirmed(true) == 1);
  REQUIRE(tracker.first_confirmed_birth(true));
  CHECK(*tracker.first_confirmed_birth(true) == doctest::Approx(born));
}

TEST_CASE("two bubbles that merge leave one; the other ends") {
  PhaseTracker tracker({.dx = 1, .persistence = 0, .min_bins = 3});
  tracker.add(0, row_with(300, {{50, 40}, {100, 20}}), 0.12);  // bubbles of 40 and 20, 10 apart
  tracker.add(1, row_with(300, {{50, 70}}), 0.12);             // merged
  std::size_t alive = 0, ended = 0;
  for (const TrackedRegion& t : tracker.tracks())
    if (t.dilute) (t.alive ? alive : ended) += 1;
  CHECK(alive == 1);
  CHECK(ended == 1);
  // The one that goes on is the larger one's track (the larger overlap).
  for (const TrackedRegion& t : tracker.tracks())
    if (t.dilute && t.alive) CHECK(t.left.front() == doctest::Approx(50));
}

TEST_CASE("a uniform row has no region") {
  PhaseTracker tracker({.dx = 1, .persistence = 0, .min_bins = 3});
  tracker.add(0, std::vector<double>(100, 0.2), 0.12);
  tracker.add(1, std::vector<double>(100, 0.05), 0.12);
  CHECK(tracker.tracks().empty());
  CHECK(tracker.confirmed(true) == 0);
  CHECK(tracker.confirmed(false) == 0);
}

TEST_CASE("a patch carried along faster than half its width per persistence time is no bubble; standing, it is") {
  // 20 bins (40 length units) wide, persistence 500: carried at 0.2 per time unit it moves
  // 100 in that time, more than its half width 20.
  PhaseTracker moving({.dx = 2, .persistence = 500, .min_bins = 3}), standing({.dx = 2, .persistence = 500, .min_bins = 3});
  for (int step = 0; step <= 200; ++step) {
    moving.add(10.0 * step, row_with(100, {{step, 20}}), 0.12);
    standing.add(10.0 * step, row_with(100, {{40, 20}}), 0.12);
  }
  CHECK(moving.confirmed(true) == 0);
  CHECK(!moving.first_confirmed_birth(true));
  CHECK(standing.confirmed(true) == 1);
  CHECK(standing.first_confirmed_birth(true) == 0);
}
