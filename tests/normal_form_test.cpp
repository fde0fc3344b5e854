// The normal form's solver (continuum/normal_form.hpp): conservation of the mean, the
// Lyapunov functional, the linear growth rates against the dispersion relation, the
// spinodal against the metastable band, the refusal of unstable steps, determinism, and
// the bubble count.
#include <doctest/doctest.h>

#include <cmath>
#include <complex>
#include <cstring>
#include <stdexcept>
#include <string>
#include <vector>

#include "shaker/continuum/normal_form.hpp"
#include "shaker/continuum/normal_form_diagnostics.hpp"
#include "shaker/continuum/normal_form_initial.hpp"
#include "shaker/continuum/normal_form_stability.hpp"

using namespace shaker::continuum;

namespace {

constexpr double paper_eps = -6.6e-4, paper_nu = 2;

NormalFormParameters small_domain(double dt = 2) {
  return {.eps = paper_eps, .nu = paper_nu, .length = 1200, .points = 256, .dt = dt};
}

NormalFormSolver from_profile(const NormalFormParameters& p, const InitialProfile& profile) {
  const std::vector<double> u = initial_u(p, profile), j(p.points, 0.0);
  return NormalFormSolver(p, u, j);
}

double grid_mean(const std::vector<double>& u) {
  double s = 0;
  for (const double v : u) s += v;
  return s / double(u.size());
}

// The larger root of lambda^2 + nu k^2 lambda + k^2 (eps + 3 ubar^2 + k^2) = 0 (real part).
std::complex<double> dispersion_root(double eps, double nu, double ubar, double k) {
  const double b = nu * k * k, c = k * k * (eps + 3 * ubar * ubar + k * k);
  return (-b + std::sqrt(std::complex<double>(b * b - 4 * c))) / 2.0;
}

}  // namespace

TEST_CASE("the mean of u is conserved to round-off") {
  const NormalFormParameters p = small_domain();
  NormalFormSolver s = from_profile(p, {.mean = 3e-3, .noise = 1e-3, .seed = 3});
  const double mean0 = s.mean_u(), grid0 = grid_mean(s.u());
  CHECK(std::abs(grid0 - 3e-3) < 1e-17);
  s.advance(40000);  // t = 8e4: separated into bubbles
  const std::vector<double> u = s.u();
  const FieldRange r = field_range(u);
  MESSAGE("u in [" << r.min << ", " << r.max << "], grid mean drift " << grid_mean(u) - grid0);
  CHECK(r.max - r.min > 0.04);  // it did separate
  CHECK(s.mean_u() == mean0);   // mode 0 is never touched
  CHECK(std::abs(grid_mean(u) - grid0) < 1e-17);
}

TEST_CASE("H never rises, and falls by the integral of the dissipation") {
  // Small noise about u = 0 separates into bubbles (t ~ 4e4) and relaxes: H falls by
  // 1e-4, mostly during the separation. H and the dissipation are sampled at every step;
  // the balance is taken from t = 100, once the noise's short waves (rates up to
  // nu k_max^2 = 0.9) have decayed, which a trapezoid over steps of 2 would not follow.
  const NormalFormParameters p = small_domain();
  NormalFormSolver s = from_profile(p, {.mean = 0.0, .noise = 1e-3, .seed = 5});
  const double h0 = s.lyapunov();
  double h = h0, largest_rise = -1, dissipated = 0, d = s.dissipation(), h100 = 0;
  for (int i = 1; i <= 40000; ++i) {
    s.step();
    const double h1 = s.lyapunov(), d1 = s.dissipation();
    largest_rise = std::max(largest_rise, (h1 - h) / std::abs(h0));
    if (s.time() > 100) dissipated += p.dt * (d + d1) / 2;  // trapezoid
    if (s.time() == 100) h100 = h1;
    h = h1;
    d = d1;
  }
  MESSAGE("H " << h0 << " -> " << h100 << " (t = 100) -> " << h << " (t = 8e4); fall from t = 100 " << h100 - h
               << ", integral of nu (d_x j)^2 " << dissipated
               << "; largest change between steps, relative to |H0|: " << largest_rise);
  CHECK(h < h0);
  CHECK(largest_rise <= 1e-14);
  CHECK(std::abs((h100 - h) - dissipated) < 0.01 * (h100 - h));
}

TEST_CASE("small perturbations grow or decay at the rate of the dispersion relation") {
  // A single mode, started on the eigenvector of the larger root, about a uniform ubar.
  struct Case {
    double ubar;
    std::size_t n;
  };
  for (const Case c : {Case{0.0, 3}, Case{0.0, 8}, Case{0.01, 2}, Case{0.02, 4}, Case{0.02, 20}, Case{0.0, 60}}) {
    const NormalFormParameters p = small_domain(1);
    const double k = p.wavenumber(c.n), delta = 1e-7;
    const std::complex<double> lambda = dispersion_root(p.eps, p.nu, c.ubar, k);
    std::vector<double> u(p.points), j(p.points);
    for (std::size_t m = 0; m < p.points; ++m) {
      const double x = double(m) * p.dx();
      u[m] = c.ubar + delta * std::cos(k * x);
      j[m] = -lambda.real() / k * delta * std::sin(k * x);  // d_t u = -d_x j = lambda (u - ubar)
    }
    const bool real_root = std::abs(lambda.imag()) < 1e-14;
    NormalFormSolver s(p, u, j);
    // Over 5 e-foldings (at most 4000 steps): a decaying mode stays far above the
    // round-off that the other modes hold.
    const std::uint64_t steps = std::min<std::uint64_t>(4000, std::uint64_t(5 / std::abs(lambda.real())));
    s.advance(steps);
    const double t = double(steps) * p.dt;
    const std::complex<double> u_n = s.u_hat()[c.n];
    if (real_root) {
      // Started on the eigenvector of the larger root: it grows (or decays) at that rate.
      const double measured = std::log(2 * std::abs(u_n) / delta) / t;
      MESSAGE("ubar " << c.ubar << " k " << k << ": lambda_+ " << lambda.real() << ", measured " << measured);
      CHECK(std::abs(measured - lambda.real()) < 1e-3 * std::abs(lambda.real()));
    } else {
      // A complex pair (damped waves): the mode is the sum of both roots' terms,
      // u_n(t) = c+ e^{lambda+ t} + c- e^{lambda- t}, c+ + c- = u_n(0) and
      // lambda+ c+ + lambda- c- = d_t u_n(0) = Re(lambda) u_n(0) for the j above.
      const std::complex<double> minus = std::conj(lambda), u0 = delta / 2;
      const std::complex<double> c_plus = (lambda.real() * u0 - minus * u0) / (lambda - minus), c_minus = u0 - c_plus;
      const std::complex<double> exact = c_plus * std::exp(lambda * t) + c_minus * std::exp(minus * t);
      MESSAGE("ubar " << c.ubar << " k " << k << ": lambda_+ " << lambda << ", u_n(t = " << t << ") " << u_n
                      << " against " << exact);
      CHECK(std::abs(u_n - exact) < 1e-3 * std::abs(u0) * std::exp(lambda.real() * t));
    }
  }
}

TEST_CASE("inside the spinodal small noise separates the phases; in the metastable band it does not") {
  const double spinodal = std::sqrt(-paper_eps / 3), coexistence = std::sqrt(-paper_eps);
  const NormalFormParameters p = small_domain();
  struct Case {
    double mean;
    bool separates;
  };
  for (const Case c : {Case{0.0, true}, Case{0.5 * spinodal, true},
                       Case{0.5 * (spinodal + coexistence), false}, Case{0.9 * coexistence, false}}) {
    NormalFormSolver s = from_profile(p, {.mean = c.mean, .noise = 1e-3, .seed = 7});
    s.advance(50000);  // t = 1e5
    const std::vector<double> u = s.u();
    const FieldRange r = field_range(u);
    MESSAGE("mean " << c.mean << ": u in [" << r.min << ", " << r.max << "], spread / 2 sqrt(-eps) = "
                    << (r.max - r.min) / (2 * coexistence) << ", bubbles " << count_bubbles(u, c.mean, p.eps));
    if (c.separates) {
      CHECK(r.max - r.min > 1.8 * coexistence);
      CHECK(count_bubbles(u, c.mean, p.eps) >= 1);
    } else {
      CHECK(r.max - r.min < 2e-3);  // the noise's own spread, +- 1e-3, decays
      CHECK(count_bubbles(u, c.mean, p.eps) == 0);
    }
  }
}

TEST_CASE("a probe finds the three regions of the phase diagram where the mean-field lines put them") {
  // Away from the lines, where a finite run must agree with them: half-way into the
  // spinodal, the middle of the metastable band, beyond coexistence, and eps > 0.
  const double spinodal = std::sqrt(-paper_eps / 3), coexistence = std::sqrt(-paper_eps);
  const StabilityProbe probe{.t_end = 1e5, .noise = 1e-3, .seed = 3};
  struct Case {
    double eps, mean;
    Stability expected;
  };
  for (const Case c : {Case{paper_eps, 0.5 * spinodal, Stability::unstable},
                       Case{paper_eps, 0.5 * (spinodal + coexistence), Stability::metastable},
                       Case{paper_eps, 1.3 * coexistence, Stability::stable},
                       Case{-paper_eps, 0.5 * spinodal, Stability::stable}}) {
    REQUIRE(predicted_stability(c.eps, c.mean) == c.expected);
    // The paper's domain: a bubble at the band's middle fills a tenth of it, a few
    // interface widths.
    const NormalFormParameters p{.eps = c.eps, .nu = paper_nu, .length = 5400, .points = 1024, .dt = 2};
    const ProbeResult r = probe_stability(p, c.mean, probe);
    MESSAGE("eps " << c.eps << " mean " << c.mean << ": " << std::string(name(r.stability)) << " (bubbles from noise "
                   << r.bubbles_from_noise << ", from the nucleus " << r.bubbles_from_nucleus << ")");
    CHECK(r.stability == c.expected);
  }
  NormalFormParameters critical = small_domain();
  critical.eps = 0;
  CHECK_THROWS_AS(probe_stability(critical, 0.01, probe), std::invalid_argument);
}

TEST_CASE("a time step beyond the stability limit is refused, naming the step and the limit") {
  NormalFormParameters p = small_domain(1e4);
  const std::vector<double> u = initial_u(p, {.mean = 0.0, .noise = 1e-4}), j(p.points, 0.0);
  std::string message;
  try {
    NormalFormSolver s(p, u, j);
  } catch (const std::invalid_argument& e) {
    message = e.what();
  }
  MESSAGE(message);
  REQUIRE(message.find("time step 10000 is beyond the stability limit") != std::string::npos);
  const double amplitude = checked_amplitude(p, u);
  const double limit = stable_time_step_limit(p, amplitude);
  p.dt = limit;
  CHECK_NOTHROW(NormalFormSolver(p, u, j));
  p.dt = 1.1 * limit;
  CHECK_THROWS_AS(NormalFormSolver(p, u, j), std::invalid_argument);
}

TEST_CASE("small time steps are stable, and the limit found from them is the limit found from large ones") {
  // The paper's parameters on a short domain (shaker-normal-form --points 64 --length 400).
  NormalFormParameters p{.eps = paper_eps, .nu = paper_nu, .length = 400, .points = 64, .dt = 1};
  const std::vector<double> u = initial_u(p, {.mean = 0.0, .noise = 1e-4}), j(p.points, 0.0);
  const double amplitude = checked_amplitude(p, u);
  const double from_large = stable_time_step_limit(p, amplitude);
  for (const double dt : {1e-3, 1e-5, 1e-7}) {
    p.dt = dt;
    CAPTURE(dt);
    CHECK(check_stability(p, etd2_propagators(p), amplitude).stable);
    CHECK(stable_time_step_limit(p, amplitude) == doctest::Approx(from_large).epsilon(0.003));
  }
}

TEST_CASE("the same seed gives the same bits") {
  const NormalFormParameters p = small_domain();
  auto run = [&](std::uint64_t seed) {
    NormalFormSolver s = from_profile(p, {.mean = 5e-3, .noise = 1e-3, .seed = seed});
    s.advance(500);
    return s.u();
  };
  const std::vector<double> a = run(11), b = run(11), c = run(12);
  CHECK(std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0);
  CHECK(a != c);
}

TEST_CASE("bubbles: runs below 0 that reach half the coexisting phase, across the seam too") {
  const double eps = -6.6e-4, theta = std::sqrt(-eps) / 2;
  std::vector<double> u(100, 0.02);
  CHECK(count_bubbles(u, 0.01, eps) == 0);
  for (int i = 10; i < 20; ++i) u[i] = -0.025;   // a bubble
  for (int i = 40; i < 43; ++i) u[i] = -0.5 * theta;  // a shallow dip: not a bubble
  for (int i = 95; i < 100; ++i) u[i] = -0.025;  // a bubble across the seam ...
  for (int i = 0; i < 3; ++i) u[i] = -0.025;     // ... counted once
  CHECK(count_bubbles(u, 0.01, eps) == 2);
  u[15] = -0.1 * theta;  // noise within a bubble does not split it
  CHECK(count_bubbles(u, 0.01, eps) == 2);
  for (double& v : u) v = -v;  // mean < 0: the minority phase is u > 0
  CHECK(count_bubbles(u, -0.01, eps) == 2);
}
