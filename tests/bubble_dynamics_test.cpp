// The pieces that measure a bubble's motion (analysis/bubble_dynamics.hpp): a step in a
// noisy profile is found where it is and deep; white noise rarely passes for one; the
// Theil-Sen slope ignores a fifth of wild points; a damped oscillation on a trend is
// fitted to its period and damping, and a trend with noise holds none.
#include <doctest/doctest.h>

#include <cmath>
#include <random>
#include <vector>

#include "shaker/analysis/bubble_dynamics.hpp"

using namespace shaker::analysis;

TEST_CASE("a step in a noisy profile is found at its place, and white noise seldom passes for one") {
  std::mt19937_64 gen(11);
  std::normal_distribution<double> noise(0, 0.05);
  std::vector<double> profile(120);
  for (std::size_t i = 0; i < profile.size(); ++i) profile[i] = (i < 45 ? 1.3 : 1.0) + noise(gen);
  const auto step = fit_step(profile, 3);
  REQUIRE(step);
  CHECK(step->at >= 43);
  CHECK(step->at <= 47);
  CHECK(step->inner == doctest::Approx(1.3).epsilon(0.03));
  CHECK(step->outer == doctest::Approx(1.0).epsilon(0.03));
  CHECK(step->significance > 10);
  // A profile that steps up holds no front.
  std::vector<double> rising(profile.rbegin(), profile.rend());
  const auto up = fit_step(rising, 3);
  CHECK((!up || up->significance < front_significance));

  int passed = 0;
  const int trials = 400;
  for (int k = 0; k < trials; ++k) {
    for (double& v : profile) v = 1 + noise(gen);
    const auto s = fit_step(profile, 3);
    passed += s && s->significance >= front_significance;
  }
  MESSAGE("white noise passed for a front in " << passed << " of " << trials << " profiles");
  CHECK(passed < trials / 10);
  CHECK(!fit_step(std::vector<double>(5, 1.0), 3));  // too short for two parts
}

TEST_CASE("the Theil-Sen slope ignores a fifth of wild points") {
  std::vector<double> x, y;
  for (int i = 0; i < 50; ++i) {
    x.push_back(i);
    y.push_back(i % 5 == 0 ? 1000.0 * ((i * 7919) % 13) : 3 + 0.25 * i);
  }
  CHECK(theil_sen_slope(x, y) == doctest::Approx(0.25).epsilon(1e-9));
  CHECK(std::isnan(theil_sen_slope(std::vector<double>{1, 1}, std::vector<double>{2, 3})));
  // A long series (a run sampled densely) is thinned, not held pair by pair.
  std::vector<double> long_x, long_y;
  for (int i = 0; i < 100000; ++i) long_x.push_back(0.01 * i), long_y.push_back(-2 + 0.5 * 0.01 * i);
  CHECK(theil_sen_slope(long_x, long_y) == doctest::Approx(0.5).epsilon(1e-9));
}

TEST_CASE("a damped oscillation on a trend is fitted to its period and damping; noise on a trend holds none") {
  std::mt19937_64 gen(5);
  std::normal_distribution<double> noise(0, 0.5);
  std::vector<double> t, y, flat;
  for (int i = 0; i < 300; ++i) {
    const double s = 10.0 * i;
    t.push_back(s);
    y.push_back(50 + 0.01 * s + 8 * std::exp(-s / 900) * std::cos(2 * M_PI * s / 330 + 0.7) + noise(gen));
    flat.push_back(50 + 0.01 * s + noise(gen));
  }
  const auto fit = fit_damped_oscillation(t, y);
  REQUIRE(fit);
  CHECK(fit->period == doctest::Approx(330).epsilon(0.03));
  CHECK(fit->damping_time == doctest::Approx(900).epsilon(0.15));
  CHECK(fit->amplitude == doctest::Approx(8).epsilon(0.15));
  CHECK(fit->explained > 0.8);
  std::vector<double> dense_t, dense_y;  // the same oscillation sampled 100 times as often
  for (int i = 0; i < 30000; ++i) {
    const double s = 0.1 * i;
    dense_t.push_back(s);
    dense_y.push_back(50 + 0.01 * s + 8 * std::exp(-s / 900) * std::cos(2 * M_PI * s / 330 + 0.7));
  }
  const auto dense = fit_damped_oscillation(dense_t, dense_y);
  REQUIRE(dense);
  CHECK(dense->period == doctest::Approx(330).epsilon(0.03));
  const auto none = fit_damped_oscillation(t, flat);
  CHECK((!none || none->explained < 0.5));
  CHECK(!fit_damped_oscillation(std::vector<double>(5, 0.0), std::vector<double>(5, 1.0)));
}
