// The van der Waals analysis of p_xx(n0) on synthetic curves whose answers are known: a
// cubic loop p = p_M + b (n - n_M) + c (n - n_M)^3 (b < 0 < c) has its spinodals at
// n_M -+ sqrt(-b / 3c), its Maxwell point at n_M and, being odd about n_M, coexistence at
// n_M -+ sqrt(-b / c) and pressure p_M; a family with b = -k (q - q_c) has its critical
// point at q_c.
#include <doctest/doctest.h>

#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include "shaker/analysis/equation_of_state.hpp"

using namespace shaker::analysis;

namespace {

struct Cubic {
  double p_m = 0.05, n_m = 0.3, b = -0.02, c = 4;
  double operator()(double n) const { return p_m + b * (n - n_m) + c * std::pow(n - n_m, 3); }
  double spinodal_half_width() const { return std::sqrt(-b / (3 * c)); }
  double coexistence_half_width() const { return std::sqrt(-b / c); }
};

// `seeds` noisy measurements of `curve` at each of `points` densities in [lo, hi].
template <class Curve>
std::vector<StatePoint> sweep(const Curve& curve, double lo, double hi, int points, int seeds, double noise,
                              std::uint64_t seed) {
  std::mt19937_64 gen(seed);
  std::normal_distribution<double> gauss(0, noise);
  std::vector<StatePoint> out;
  for (int k = 0; k < points; ++k) {
    StatePoint p;
    p.n0 = lo + (hi - lo) * k / (points - 1);
    for (int s = 0; s < seeds; ++s) p.per_seed.push_back(curve(p.n0) + gauss(gen));
    out.push_back(p);
  }
  return out;
}

}  // namespace

TEST_CASE("a cubic loop: spinodals, Maxwell point and equal-area coexistence are recovered") {
  const Cubic cubic;
  const double noise = 2e-5;  // per seed; the loop's depth is 2 |b| w / 3 ~ 1e-3
  const LoopAnalysis a = analyse_loop(sweep(cubic, 0.15, 0.45, 16, 4, noise, 3));
  const double ws = cubic.spinodal_half_width(), wc = cubic.coexistence_half_width();
  std::printf("spinodals %.5f +- %.5f, %.5f +- %.5f (exact %.5f, %.5f)\n", a.spinodal_low.value, a.spinodal_low.error,
              a.spinodal_high.value, a.spinodal_high.error, cubic.n_m - ws, cubic.n_m + ws);
  std::printf("coexistence %.5f +- %.5f, %.5f +- %.5f (exact %.5f, %.5f), Maxwell %.5f +- %.5f, loop share %.3f\n",
              a.coexistence_low.value, a.coexistence_low.error, a.coexistence_high.value, a.coexistence_high.error,
              cubic.n_m - wc, cubic.n_m + wc, a.maxwell.value, a.maxwell.error, a.loop_share);
  REQUIRE(a.shape.loop);
  REQUIRE(a.shape.coexistence_found);
  CHECK(a.loop_share > 0.99);
  // Within 4 bootstrap errors, and the errors themselves small.
  for (const auto& [estimate, exact] : {std::pair{a.spinodal_low, cubic.n_m - ws}, std::pair{a.spinodal_high, cubic.n_m + ws},
                                        std::pair{a.maxwell, cubic.n_m}, std::pair{a.coexistence_low, cubic.n_m - wc},
                                        std::pair{a.coexistence_high, cubic.n_m + wc}}) {
    CHECK(std::abs(estimate.value - exact) < 4 * estimate.error);
    CHECK(estimate.error < 0.01);
  }
  CHECK(std::abs(a.coexistence_pressure.value - cubic.p_m) < 4 * a.coexistence_pressure.error);
  // The loop's extremes are the curve at the spinodals.
  const double top = cubic(cubic.n_m - ws), bottom = cubic(cubic.n_m + ws);
  std::printf("loop from %.6f +- %.6f to %.6f +- %.6f, depth %.5f +- %.5f (exact %.6f, %.6f, %.5f)\n",
              a.loop_top.value, a.loop_top.error, a.loop_bottom.value, a.loop_bottom.error, a.loop_depth.value,
              a.loop_depth.error, top, bottom, (top - bottom) / top);
  for (const auto& [estimate, exact] : {std::pair{a.loop_top, top}, std::pair{a.loop_bottom, bottom},
                                        std::pair{a.loop_depth, (top - bottom) / top}})
    CHECK(std::abs(estimate.value - exact) < 4 * estimate.error);
  // The fit is good: chi^2 near its degrees of freedom.
  CHECK(a.fit.chi2 < a.fit.dof + 4 * std::sqrt(2.0 * a.fit.dof));

  SUBCASE("exact data: to the fit's round-off") {
    const LoopAnalysis exact = analyse_loop(sweep(cubic, 0.15, 0.45, 16, 2, 1e-12, 1));
    REQUIRE(exact.shape.coexistence_found);
    CHECK(exact.shape.spinodal_low == doctest::Approx(cubic.n_m - ws).epsilon(1e-6));
    CHECK(exact.shape.spinodal_high == doctest::Approx(cubic.n_m + ws).epsilon(1e-6));
    CHECK(exact.shape.maxwell == doctest::Approx(cubic.n_m).epsilon(1e-6));
    CHECK(exact.shape.coexistence_low == doctest::Approx(cubic.n_m - wc).epsilon(1e-6));
    CHECK(exact.shape.coexistence_high == doctest::Approx(cubic.n_m + wc).epsilon(1e-6));
    CHECK(exact.shape.coexistence_pressure == doctest::Approx(cubic.p_m).epsilon(1e-8));
    CHECK(exact.shape.loop_depth == doctest::Approx((top - bottom) / top).epsilon(1e-6));
    // The curve is the normal form's cubic: its coefficients, and phases at equal areas.
    CHECK(exact.shape.normal_form_b == doctest::Approx(cubic.b).epsilon(1e-6));
    CHECK(exact.shape.normal_form_c == doctest::Approx(cubic.c).epsilon(1e-5));
    CHECK(exact.shape.normal_form_low == doctest::Approx(exact.shape.coexistence_low).epsilon(1e-6));
    CHECK(exact.shape.normal_form_high == doctest::Approx(exact.shape.coexistence_high).epsilon(1e-6));
  }
  SUBCASE("a sweep that stops inside the loop finds the spinodals but no coexistence") {
    const LoopAnalysis cut = analyse_loop(sweep(cubic, 0.24, 0.45, 14, 4, noise, 5));  // coexistence at 0.229
    REQUIRE(cut.shape.loop);
    CHECK(!cut.shape.coexistence_found);
  }
}

TEST_CASE("a monotonic equation of state has no loop, and noise does not invent one") {
  // Rising, with a shoulder where the slope is near zero: the hardest case for a false loop.
  Cubic shoulder;
  shoulder.b = 0.002;
  int false_loops = 0;
  const int trials = 20;
  for (int t = 0; t < trials; ++t) {
    const LoopAnalysis a = analyse_loop(sweep(shoulder, 0.15, 0.45, 16, 4, 2e-4, 100 + t));
    if (a.shape.loop) ++false_loops;
  }
  std::printf("false loops: %d of %d noisy monotonic sweeps\n", false_loops, trials);
  // At 3 standard errors a false loop is rare; 2 of 20 would be a 1-in-70 event at the
  // 0.5% rate the steepest-point selection allows.
  CHECK(false_loops <= 1);
  const LoopAnalysis clean = analyse_loop(sweep(shoulder, 0.15, 0.45, 16, 4, 1e-6, 7));
  CHECK(!clean.shape.loop);
  CHECK(clean.loop_share < 0.05);
}

TEST_CASE("a family of loops opening as q - q_c gives the critical point with its error") {
  // b = -k (q - q_c): the spinodal half-width squared, -b / 3c, is linear in q; n_M drifts
  // linearly with q.
  const double q_c = 0.005, k = 4, n_c = 0.3, drift = 2;
  std::vector<double> qs;
  std::vector<LoopAnalysis> loops;
  for (const double q : {0.003, 0.004, 0.006, 0.007, 0.008}) {
    Cubic curve;
    curve.b = -k * (q - q_c);
    curve.n_m = n_c + drift * (q - q_c);
    qs.push_back(q);
    loops.push_back(analyse_loop(sweep(curve, 0.15, 0.45, 16, 4, 2e-5, std::uint64_t(q * 1e6))));
  }
  CHECK(!loops[0].shape.loop);
  CHECK(!loops[1].shape.loop);
  CHECK(loops[3].shape.loop);
  const CriticalPoint c = critical_point(qs, loops);
  std::printf("critical q: %.5f +- %.5f (exact %.5f), critical n0: %.4f +- %.4f (exact %.4f)\n", c.q.value, c.q.error,
              q_c, c.n0.value, c.n0.error, n_c);
  CHECK(c.bracketed);
  CHECK(std::abs(c.q.value - q_c) < 4 * c.q.error);
  CHECK(std::abs(c.n0.value - n_c) < 4 * c.n0.error);
  CHECK(c.q.error < 0.001);
}

TEST_CASE("the analysis refuses points without an error, and a sweep without points") {
  std::vector<StatePoint> points = sweep(Cubic{}, 0.15, 0.45, 16, 4, 1e-4, 1);
  points[3].per_seed.resize(1);
  CHECK_THROWS_AS(analyse_loop(points), std::invalid_argument);
  CHECK_THROWS_AS(analyse_loop(sweep(Cubic{}, 0.15, 0.45, 5, 4, 1e-4, 1)), std::invalid_argument);  // degree 5 needs 7
  // Every point of a sweep left out (their seeds collapsed): nothing to fit.
  CHECK_THROWS_AS(analyse_loop({}), std::invalid_argument);
}

TEST_CASE("a fit range leaves the sweep's far points out of the loop, and moves it when they pull") {
  const Cubic cubic;
  const double ws = cubic.spinodal_half_width();
  // The cubic over 0.15-0.45, then two denser points on a steeper law (a crowded gas's
  // pressure climbing faster than the loop's cubic): one polynomial over all of them bends.
  std::vector<StatePoint> points = sweep(cubic, 0.15, 0.45, 16, 4, 2e-5, 7);
  std::mt19937_64 gen(11);
  std::normal_distribution<double> gauss(0, 2e-5);
  for (const double n : {0.5, 0.55}) {
    StatePoint far{n, {}};
    for (int s = 0; s < 4; ++s) far.per_seed.push_back(cubic(n) + 40 * std::pow(n - 0.45, 2) + gauss(gen));
    points.push_back(far);
  }
  LoopSettings inside;
  inside.fit_n0_max = 0.46;
  const LoopAnalysis pulled = analyse_loop(points), fitted = analyse_loop(points, inside);
  REQUIRE(fitted.shape.loop);
  std::printf("upper spinodal: all points %.5f, up to 0.46 %.5f +- %.5f (exact %.5f)\n", pulled.shape.spinodal_high,
              fitted.spinodal_high.value, fitted.spinodal_high.error, cubic.n_m + ws);
  CHECK(std::abs(fitted.spinodal_high.value - (cubic.n_m + ws)) < 4 * fitted.spinodal_high.error);
  CHECK(std::abs(fitted.spinodal_low.value - (cubic.n_m - ws)) < 4 * fitted.spinodal_low.error);
  // The points outside the range count for nothing: the same analysis as without them.
  const LoopAnalysis alone = analyse_loop(std::vector<StatePoint>(points.begin(), points.begin() + 16));
  CHECK(fitted.shape.spinodal_high == alone.shape.spinodal_high);
  CHECK(fitted.coexistence_low.value == alone.coexistence_low.value);
  CHECK(fitted.fit.dof == alone.fit.dof);
  // The far points do pull the whole-sweep fit, by far more than its errors.
  CHECK(!(pulled.shape.loop &&
          std::abs(pulled.shape.spinodal_high - (cubic.n_m + ws)) < 10 * fitted.spinodal_high.error));
  // A range that leaves too few points for the degree, or none, is refused.
  LoopSettings narrow;
  narrow.fit_n0_min = 0.29, narrow.fit_n0_max = 0.33;
  CHECK_THROWS_AS(analyse_loop(points, narrow), std::invalid_argument);
  narrow.fit_n0_min = 0.6, narrow.fit_n0_max = 0.7;
  CHECK_THROWS_AS(analyse_loop(points, narrow), std::invalid_argument);
}
