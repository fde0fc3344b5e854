// The pieces of phase detection on rows of rho(x) (analysis/phase_regions.hpp): periodic
// smoothing keeps the mean; Otsu's split finds two phases where there are two and none in
// a fluctuating homogeneous gas (the paper's box carries density streaks with a spread
// of ~0.04 over 10-diameter bins long before any bubble); regions cross the seam, and
// excursions narrower than the minimum width do not split a region.
#include <doctest/doctest.h>

#include <cmath>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "shaker/analysis/phase_regions.hpp"

using namespace shaker::analysis;

namespace {

// A homogeneous gas's rho(x) in `bins` bins: mean 0.15 with streaks, correlated over a
// few bins (white noise smoothed over 5 bins, scaled to a spread of `spread`).
std::vector<double> streaky_gas(std::size_t bins, double spread, std::uint64_t seed) {
  std::mt19937_64 gen(seed);
  std::normal_distribution<double> gauss(0, 1);
  std::vector<double> white(bins);
  for (double& w : white) w = gauss(gen);
  std::vector<double> row = smooth_periodic(white, 5);
  double s2 = 0;
  for (const double v : row) s2 += v * v / double(bins);
  for (double& v : row) v = 0.15 + spread * v / std::sqrt(s2);
  return row;
}

}  // namespace

TEST_CASE("periodic smoothing keeps the mean and wraps round the seam") {
  std::vector<double> row(50, 0.0);
  row[0] = 7;
  const std::vector<double> s = smooth_periodic(row, 5);
  double sum = 0;
  for (const double v : s) sum += v;
  CHECK(sum == doctest::Approx(7).epsilon(1e-14));
  for (const std::size_t i : {48u, 49u, 0u, 1u, 2u}) CHECK(s[i] == doctest::Approx(7.0 / 5));
  CHECK(s[3] == 0);
  CHECK(s[47] == 0);
  CHECK_THROWS_AS(smooth_periodic(row, 4), std::invalid_argument);
}

TEST_CASE("Otsu's split finds two phases where there are two, and none in a streaky homogeneous gas") {
  // A bubble (0.05) over 30% of the box in a dense gas (0.22), each with the gas's own
  // streaks.
  const std::size_t bins = 1000;
  std::vector<double> separated = streaky_gas(bins, 0.02, 3);
  for (std::size_t i = 0; i < bins; ++i) separated[i] += i < 300 ? 0.05 - 0.15 : 0.22 - 0.15;
  const PhaseSplit two = split_phases(separated);
  MESSAGE("separated: threshold " << two.threshold << ", means " << two.low_mean << " and " << two.high_mean
                                  << ", Ashman's D " << two.separation);
  CHECK(two.bimodal);
  CHECK(two.threshold > 0.08);
  CHECK(two.threshold < 0.19);
  CHECK(two.low_mean == doctest::Approx(0.05).epsilon(0.1));
  CHECK(two.high_mean == doctest::Approx(0.22).epsilon(0.05));

  for (const std::uint64_t seed : {1u, 2u, 3u, 4u}) {
    const PhaseSplit one = split_phases(streaky_gas(bins, 0.04, seed));
    MESSAGE("homogeneous, seed " << seed << ": Ashman's D " << one.separation);
    CHECK(!one.bimodal);
  }
}

TEST_CASE("regions: one across the seam, narrow excursions absorbed, a uniform row is one region") {
  std::vector<double> row(100, 0.2);
  for (std::size_t i = 90; i < 100; ++i) row[i] = 0.05;  // a bubble across the seam
  for (std::size_t i = 0; i < 15; ++i) row[i] = 0.05;
  row[5] = 0.3;                                          // a dense blip inside it
  for (std::size_t i = 50; i < 53; ++i) row[i] = 0.05;  // a light streak in the dense gas
  const std::vector<Region> r = find_regions(row, 0.12, 5);
  REQUIRE(r.size() == 2);
  CHECK(r[0].dilute);
  CHECK(r[0].first == 90);
  CHECK(r[0].bins == 25);
  CHECK(!r[1].dilute);
  CHECK(r[1].first == 15);
  CHECK(r[1].bins == 75);
  CHECK(r[0].mean == doctest::Approx((24 * 0.05 + 0.3) / 25));

  const std::vector<Region> uniform = find_regions(std::vector<double>(40, 0.15), 0.12, 5);
  REQUIRE(uniform.size() == 1);
  CHECK(!uniform[0].dilute);
  CHECK(uniform[0].bins == 40);
}

TEST_CASE("regions with hysteresis: a streak that only dips below the threshold is not a bubble") {
  // Dense gas at 0.3 with a shallow light streak (0.24, just under the threshold 0.25) and
  // a true bubble (0.1) of the same width; both wider than min_bins.
  std::vector<double> row(200, 0.3);
  for (std::size_t i = 40; i < 70; ++i) row[i] = 0.24;
  for (std::size_t i = 120; i < 150; ++i) row[i] = 0.1;
  const PhaseSplit split{.threshold = 0.25, .low_mean = 0.1, .high_mean = 0.3, .low_weight = 0.15, .separation = 5,
                         .bimodal = true};
  const PhaseCores cores = cores_of(split, split.threshold);
  CHECK(cores.dilute_below == doctest::Approx(0.175));
  CHECK(cores.dense_above == doctest::Approx(0.275));

  CHECK(find_regions(row, split.threshold, 5).size() == 4);  // without hysteresis: both dips
  const std::vector<Region> r = find_regions(row, split.threshold, 5, cores);
  REQUIRE(r.size() == 2);
  CHECK(!r[0].dilute);
  CHECK(r[1].dilute);
  CHECK(r[1].first == 120);
  CHECK(r[1].bins == 30);
  // A dense bump that does not reach its core inside the bubble is absorbed the same way.
  for (std::size_t i = 130; i < 137; ++i) row[i] = 0.26;
  const std::vector<Region> bumped = find_regions(row, split.threshold, 5, cores);
  REQUIRE(bumped.size() == 2);
  CHECK(bumped[1].bins == 30);
}

TEST_CASE("a planted bubble in a streaky gas is found, once, where it is") {
  const std::size_t bins = 1024;
  std::vector<double> row = streaky_gas(bins, 0.04, 11);
  for (std::size_t i = 400; i < 600; ++i) row[i] -= 0.1;  // a bubble of 200 bins at 0.05
  const std::vector<double> smooth = smooth_periodic(row, 9);
  const PhaseSplit split = split_phases(smooth);
  REQUIRE(split.bimodal);
  const std::vector<Region> regions = find_regions(smooth, split.threshold, 20);
  std::size_t bubbles = 0;
  for (const Region& r : regions) {
    MESSAGE(std::string(r.dilute ? "dilute" : "dense") << " region from bin " << r.first << ", " << r.bins << " bins, mean "
                                             << r.mean << " (threshold " << split.threshold << ")");
    if (r.dilute) {
      ++bubbles;
      // Within the smoothing's half-width and a streak's length of the planted edges.
      CHECK(r.first >= 385);
      CHECK(r.first <= 415);
      CHECK(r.bins >= 170);
      CHECK(r.bins <= 230);
    }
  }
  CHECK(bubbles == 1);
}
