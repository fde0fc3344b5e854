// The Hertzian spring-dashpot (hertz_spring_dashpot.hpp): its force and energy, the
// continuous-time contact time its stiffness comes from, the restitution of the scheme as
// integrated (calibrated at the thermal speed, and how far it moves over impact speeds),
// the phase average's convergence, the refusals at the corners and the spread warning.
#include <doctest/doctest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "shaker/contact/head_on_collision.hpp"
#include "shaker/contact/hertz_spring_dashpot.hpp"

using namespace shaker;

namespace {

constexpr double mu = 0.5;

bool contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

// The message calibrate refuses the spec with ("" if it accepts it).
std::string refusal(const ContactSpec& spec) {
  try {
    HertzSpringDashpot::calibrate(spec);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

ContactSpec spec_q(double q, double contact_time, double steps_per_contact, double speed_scale = 1) {
  ContactSpec s;
  s.restitution = 1 - 2 * q;
  s.contact_time = contact_time;
  s.steps_per_contact = steps_per_contact;
  s.speed_scale = speed_scale;
  return s;
}

// The number after `after` in a message.
double number_after(const std::string& message, const std::string& after) {
  const auto at = message.find(after);
  REQUIRE(at != std::string::npos);
  return std::strtod(message.c_str() + at + after.size(), nullptr);
}

// The close-packed step map's conditions, computed here from the law: X <= 4 and
// Y <= 2 - X / 2 at the deepest elastic overlap of a collision at 4 x speed_scale.
bool close_packed_stable(const HertzSpringDashpot& law, double dt, double speed_scale) {
  const double v = hertz_fastest_impact * speed_scale;
  const double d = std::pow(5 * mu * v * v / (4 * law.stiffness), 0.4);
  const double x = 3 * 1.5 * law.stiffness * std::sqrt(d) * dt * dt / mu;
  const double y = 3 * law.damping * std::pow(d, 0.25) * dt / mu;
  return x <= 4 * (1 + 1e-12) && y <= (2 - x / 2) * (1 + 1e-12) + 1e-15;
}

// Impact speeds from 0.25 to 4 x speed_scale, by factors of sqrt(2).
std::vector<double> impact_speeds(double speed_scale) {
  std::vector<double> v;
  for (int i = 0; i <= 8; ++i) v.push_back(speed_scale * 0.25 * std::pow(2.0, 0.5 * i));
  return v;
}

}  // namespace

TEST_CASE("the Hertz force: k d^3/2 + gamma d^1/4 u, clamped at zero, and its potential") {
  const HertzSpringDashpot law{2.5e5, 40};
  CHECK(HertzSpringDashpot::name == "hertz");
  CHECK(law.largest_reach() == 0);
  const ContactParameters p = law.parameters();
  REQUIRE(p.size() == 2);
  CHECK(p[0].first == "stiffness");
  CHECK(p[0].second == 2.5e5);
  CHECK(p[1].first == "damping");
  CHECK(p[1].second == 40);

  for (const double overlap : {1e-6, 1e-4, 3e-3, 0.02}) {
    const double r = 1 - overlap, d = 1 - r;  // d as the law sees it (1 - r rounds)
    for (const double u : {-2.0, -0.1, 0.0, 0.5, 3.0}) {
      const ContactForce f = law.force(r, u, NoHistory{});
      const double elastic = 2.5e5 * std::pow(d, 1.5);
      const double expected = std::max(0.0, elastic + 40 * std::pow(d, 0.25) * u);
      INFO("d " << d << " u " << u);
      CHECK(f.normal_force == doctest::Approx(expected).epsilon(1e-13));
      CHECK(f.normal_force >= 0);
      CHECK(f.dissipative_force == doctest::Approx(f.normal_force - elastic).epsilon(1e-12));
      if (u == 0) CHECK(f.dissipative_force == doctest::Approx(0).epsilon(1e-12));
    }
  }
  // Separating fast at a small overlap the dashpot would pull: clamped, and the spring's
  // force is what the clamp dissipates.
  const ContactForce pulled = law.force(1 - 1e-4, -2, NoHistory{});
  CHECK(pulled.normal_force == 0);
  CHECK(pulled.dissipative_force == doctest::Approx(-2.5e5 * 1e-6).epsilon(1e-12));
  // At and beyond touching: nothing (not NaN).
  CHECK(law.force(1, 1, NoHistory{}).normal_force == 0);
  CHECK(law.force(1.01, 1, NoHistory{}).normal_force == 0);
  CHECK(law.potential_energy(1.01, NoHistory{}) == 0);

  // The potential's derivative is minus the conservative force: -dU/dr = k d^{3/2}.
  for (const double d : {1e-4, 1e-3, 1e-2, 0.05}) {
    const double h = 1e-4 * d;
    const double dudr = (law.potential_energy(1 - d + h, NoHistory{}) - law.potential_energy(1 - d - h, NoHistory{})) /
                        (2 * h);
    const double conservative = law.force(1 - d, 0, NoHistory{}).normal_force;
    INFO("d " << d);
    CHECK(-dudr == doctest::Approx(conservative).epsilon(1e-7));
    CHECK(law.potential_energy(1 - d, NoHistory{}) == doctest::Approx(0.4 * 2.5e5 * std::pow(d, 2.5)).epsilon(1e-13));
  }
}

TEST_CASE("the elastic head-on collision lasts 2.943275 d_max / v, so k gives t_c at the speed scale") {
  // The constant: twice the integral of dx / sqrt(1 - x^{5/2}) over [0, 1].
  CHECK(hertz_collision_duration ==
        doctest::Approx(0.8 * std::sqrt(M_PI) * std::tgamma(0.4) / std::tgamma(0.9)).epsilon(1e-15));
  CHECK(std::abs(hertz_collision_duration - 2.943275) < 1e-6);

  // Velocity Verlet on mu d'' = -k d^{3/2} from touching, 2e5 steps per contact; the
  // crossings of d = 0 are interpolated linearly (error ~ dt^2).
  for (const std::pair<double, double>& p : {std::pair{0.01, 1.0}, {0.003, 0.2}, {0.02, 7.0}}) {
    const double contact_time = p.first, speed_scale = p.second;
    const double k = hertz_stiffness(contact_time, speed_scale);
    for (const double v : {speed_scale, 0.25 * speed_scale, 4 * speed_scale}) {
      const double expected = contact_time * std::pow(speed_scale / v, 0.2);
      const double dt = expected / 2e5;
      double d = 0, w = v, t = 0, deepest = 0;  // w = d'
      double a = 0;
      double d_previous = 0;
      while (true) {
        w += 0.5 * dt * a;
        d_previous = d;
        d += dt * w;
        t += dt;
        if (d < 0) break;
        deepest = std::max(deepest, d);
        a = -k * d * std::sqrt(d) / mu;
        w += 0.5 * dt * a;
      }
      const double duration = t - dt * d / (d - d_previous);  // back to d = 0
      INFO("t_c " << contact_time << " speed scale " << speed_scale << " v " << v);
      CHECK(duration == doctest::Approx(expected).epsilon(1e-8));
      CHECK(hertz_contact_time(k, v) == doctest::Approx(expected).epsilon(1e-13));
      CHECK(deepest == doctest::Approx(std::pow(5 * mu * v * v / (4 * k), 0.4)).epsilon(1e-8));
    }
  }
}

TEST_CASE("calibrated, <e^2> over contact phases is alpha^2 at the speed scale, with a stable step") {
  struct Point {
    double q, contact_time, steps_per_contact, speed_scale;
  };
  const std::vector<Point> points = {{0.02, 0.01, 20, 1},     {0.02, 0.004, 5, 0.3},  {0.07, 0.01, 5, 1},
                                     {0.0032, 0.02, 50, 2.5}, {0.2, 0.01, 10, 1},     {0.45, 0.005, 40, 1},
                                     {1e-4, 0.01, 100, 1},    {0.02, 0.01, 1000, 0.7}, {0, 0.01, 20, 1},
                                     {0, 0.01, 5, 1}};
  std::printf("\n%7s %7s %7s %6s %12s %12s %11s %11s %10s\n", "q", "t_c", "t_c/dt", "v_T", "gamma", "1-<e^2>",
              "rel diff", "var/loss", "spread(e)");
  for (const Point& pt : points) {
    const ContactSpec spec = spec_q(pt.q, pt.contact_time, pt.steps_per_contact, pt.speed_scale);
    const double alpha = spec.restitution, loss = 1 - alpha * alpha;
    INFO("q " << pt.q << " t_c " << pt.contact_time << " t_c/dt " << pt.steps_per_contact << " speed scale "
              << pt.speed_scale);
    const auto c = HertzSpringDashpot::calibrate(spec);
    const double dt = spec.time_step();
    // The statistics it reports are the scheme's at the speed scale.
    const PhaseStatistics s =
        restitution_over_phases(c.law, dt, spec.speed_scale, hertz_phase_count(spec.steps_per_contact));
    CHECK(s.mean_square == c.restitution.mean_square);
    CHECK(s.mean == c.restitution.mean);
    const double rel = loss > 0 ? (1 - s.mean_square) / loss - 1 : 1 - s.mean_square;
    std::printf("%7.4g %7.4g %7.4g %6.3g %12.6g %12.6e %11.2e %11.2e %10.2e\n", pt.q, pt.contact_time,
                pt.steps_per_contact, pt.speed_scale, c.law.damping, 1 - s.mean_square, rel, c.spread_fraction,
                s.spread());
    // The root is found to the round-off of a sum of squares near 1 (1e-15 against a loss
    // of 4e-4 at q = 1e-4).
    if (loss > 0) {
      CHECK(std::abs(rel) < 1e-10);
    } else {
      CHECK(std::abs(1 - s.mean_square) < 1e-12);
    }
    CHECK(c.law.stiffness == doctest::Approx(hertz_stiffness(spec.contact_time, spec.speed_scale)).epsilon(1e-15));
    CHECK(c.law.damping >= 0);
    CHECK(close_packed_stable(c.law, dt, spec.speed_scale));
    CHECK(c.spread_fraction == doctest::Approx(loss > 0 ? s.variance() / loss : 0));
  }
  // The undamped scheme gains energy at 20 steps per contact (<e^2> = 1 + 2.6e-6), so an
  // elastic gas gets a little damping; it loses energy just above the fewest steps.
  CHECK(HertzSpringDashpot::calibrate(spec_q(0, 0.01, 20)).law.damping > 0);
  CHECK(HertzSpringDashpot::calibrate(spec_q(0, 0.01, 4.62)).law.damping == 0);
  // From ~600 steps per contact the gain (2.3e-13 at 1000) is below the calibration's
  // round-off tolerance, 1e-12: no damping.
  CHECK(HertzSpringDashpot::calibrate(spec_q(0, 0.01, 1000)).law.damping == 0);
}

TEST_CASE("the phase average is converged: hertz_phase_count against 8 times as many phases") {
  // The midpoint error falls as (phases t_c/dt)^-5/4 (the d^{1/4} cusp at phase -> 1), so
  // 8 times the phases leaves 7% of it; the count keeps it near 1e-6 of the loss.
  double worst = 0;
  for (const double spc : {5.0, 10.0, 20.0, 100.0, 1000.0, 1e4}) {
    for (const double q : {1e-4, 0.02, 0.07}) {
      const ContactSpec spec = spec_q(q, 0.01, spc);
      const auto c = HertzSpringDashpot::calibrate(spec);
      if (c.warning) continue;  // the loss is smaller than the spread there: not the point
      const double loss = 1 - spec.restitution * spec.restitution;
      const int n = hertz_phase_count(spc);
      const PhaseStatistics fine = restitution_over_phases(c.law, spec.time_step(), 1, 8 * n);
      const double error = std::abs(c.restitution.mean_square - fine.mean_square) / loss;
      std::printf("t_c/dt %6g q %6g phases %5d: |<e^2> - <e^2>_8x| / loss = %.2e\n", spc, q, n, error);
      worst = std::max(worst, error);
      INFO("t_c/dt " << spc << " q " << q);
      CHECK(error < 3e-6);
    }
  }
  std::printf("worst %.2e\n", worst);
  // 3277 phases at 5 steps per contact, 17 at 1000: N t_c/dt stays ~16384, down to 8 phases.
  CHECK(hertz_phase_count(1000) == 17);
  CHECK(hertz_phase_count(1e5) == 8);
  CHECK(hertz_phase_count(5) == 3277);
}

TEST_CASE("over impact speeds from 0.25 to 4 x the speed scale the restitution stays near alpha") {
  // In continuous time the restitution does not depend on the impact speed; the scheme's
  // does, because a contact at speed v lasts (t_c/dt) (speed_scale/v)^{1/5} steps. The
  // deviation of sqrt<e^2> from alpha is largest at the extreme speeds and falls with t_c/dt,
  // as (t_c/dt)^-1 from ~40 on (at q = 0.2). Measured, in units of 1 - alpha: 3.4e-2 (q = 0.02) and 1.4e-2
  // (q = 0.07) at 5 steps per contact, 2.2e-3 and 3.9e-3 (q = 0.2) at 10, 4.6e-4, 4.4e-4
  // and 2.1e-3 at 20, 1.3e-5 at 4000; the bounds leave ~50%.
  struct Case {
    double spc, q, bound;  // bound on |sqrt<e^2> - alpha| / (1 - alpha)
  };
  const std::vector<Case> cases = {{5, 0.02, 0.05},  {5, 0.07, 0.021},  {10, 0.02, 0.0033}, {10, 0.2, 0.006},
                                   {20, 0.02, 7e-4}, {20, 0.07, 7e-4}, {20, 0.2, 0.0031},  {4000, 0.2, 2e-5}};
  for (const Case& cs : cases) {
    const ContactSpec spec = spec_q(cs.q, 0.01, cs.spc, 0.8);
    const auto c = HertzSpringDashpot::calibrate(spec);
    const double alpha = spec.restitution, dt = spec.time_step();
    const int n = std::max(256, hertz_phase_count(cs.spc));
    double worst = 0, worst_mean = 0, widest = 0;
    for (const double v : impact_speeds(spec.speed_scale)) {
      const PhaseStatistics s = restitution_over_phases(c.law, dt, v, n);
      worst = std::max(worst, std::abs(std::sqrt(s.mean_square) - alpha) / (1 - alpha));
      worst_mean = std::max(worst_mean, std::abs(s.mean - alpha) / (1 - alpha));
      widest = std::max(widest, s.spread());
    }
    std::printf("t_c/dt %5g q %5g: max over speeds |sqrt<e^2> - alpha| = %.2e (1 - alpha), |<e> - alpha| = %.2e "
                "(1 - alpha), widest phase spread of e %.2e\n",
                cs.spc, cs.q, worst, worst_mean, widest);
    INFO("t_c/dt " << cs.spc << " q " << cs.q);
    CHECK(worst < cs.bound);
    // <e> sits below sqrt<e^2> by var(e) / (sqrt<e^2> + <e>), and var(e) <= spread^2 / 4.
    CHECK(worst_mean < cs.bound + widest * widest / (7 * alpha * (1 - alpha)));
  }
}

TEST_CASE("<e^2> falls with the damping up to the stability limit, so the bracket holds one root") {
  for (const double spc : {hertz_fewest_steps_per_contact() * 1.001, 5.0, 10.0, 20.0}) {
    const double tc = 0.01, dt = tc / spc;
    const double k = hertz_stiffness(tc, 1);
    const double d = std::pow(5 * mu * 16 / (4 * k), 0.4);
    const double x = 3 * 1.5 * k * std::sqrt(d) * dt * dt / mu;
    const double limit = (2 - x / 2) * mu / (3 * dt * std::pow(d, 0.25));
    const int n = hertz_phase_count(spc);
    double previous = std::numeric_limits<double>::infinity();
    for (int i = 0; i <= 40; ++i) {
      const double ms = restitution_over_phases(HertzSpringDashpot{k, limit * i / 40}, dt, 1, n).mean_square;
      INFO("t_c/dt " << spc << " gamma / limit " << i / 40.0);
      CHECK(ms < previous);
      previous = ms;
    }
    if (spc >= 5) {
      // The lowest restitution is the limit's (above the 0.01 floor here).
      CHECK(hertz_lowest_restitution(spc) == doctest::Approx(std::sqrt(previous)).epsilon(1e-14));
    }
  }
}

TEST_CASE("the calibration refuses its corners, naming the flag, and accepts just inside") {
  // Restitution (--q).
  for (const double alpha : {0.0, -0.1, 1.0 + 1e-12, std::nan("")}) {
    ContactSpec spec = spec_q(0, 0.01, 20);
    spec.restitution = alpha;
    INFO("alpha " << alpha);
    CHECK(contains(refusal(spec), "--q"));
  }
  CHECK(refusal(spec_q(0, 0.01, 20)).empty());
  // Contact time (--tc) and the speed scale.
  for (const double tc : {0.0, -0.01, std::numeric_limits<double>::infinity(), std::nan("")}) {
    INFO("t_c " << tc);
    CHECK(contains(refusal(spec_q(0.02, tc, 20)), "--tc"));
  }
  for (const double v : {0.0, -1.0, std::numeric_limits<double>::infinity(), std::nan("")}) {
    INFO("speed scale " << v);
    CHECK(contains(refusal(spec_q(0.02, 0.01, 20, v)), "speed scale"));
  }
  // A contact time so long that the fastest impacts would cross the centres; the quoted
  // bound is accepted.
  {
    const std::string m = refusal(spec_q(0.02, 1.2, 20));
    CHECK(contains(m, "--tc"));
    CHECK(contains(m, "lower --tc below"));
    const double quoted = number_after(m, "lower --tc below ");
    CHECK(quoted == doctest::Approx(0.9709).epsilon(1e-4));
    CHECK(refusal(spec_q(0.02, quoted, 20)).empty());
    CHECK_FALSE(refusal(spec_q(0.02, 0.9710, 20)).empty());
  }
  // Steps per contact (--steps-per-contact): non-positive, above the bound, and below the
  // stability bound 4.6055 (X = 3 k_eff dt^2 / mu = 84.84 / (t_c/dt)^2 <= 4).
  for (const double spc : {0.0, -5.0, std::nan(""), max_steps_per_contact * 1.01, 4.0,
                           hertz_fewest_steps_per_contact() * (1 - 1e-9)}) {
    INFO("t_c/dt " << spc);
    CHECK(contains(refusal(spec_q(0.02, 0.01, spc)), "--steps-per-contact"));
  }
  CHECK(hertz_fewest_steps_per_contact() == doctest::Approx(std::sqrt(84.84148488242138 / 4)).epsilon(1e-12));
  const std::string few = refusal(spec_q(0, 0.01, 4.6));
  CHECK(contains(few, "needs at least 4.606"));
  CHECK(contains(few, "raise --steps-per-contact"));
  CHECK(refusal(spec_q(0, 0.01, 4.606)).empty());
  CHECK(refusal(spec_q(0, 0.01, hertz_fewest_steps_per_contact())).empty());
  CHECK(refusal(spec_q(0, 0.01, max_steps_per_contact)).empty());
  // Every t_c/dt from the stability bound on reaches alpha = 1: near the bound the undamped
  // scheme loses energy, and where it starts to gain (~4.65) the stable damping undoes it.
  for (int i = 0; i <= 60; ++i) {
    const double spc = hertz_fewest_steps_per_contact() * (1 + 1e-12) + i * 0.025;
    INFO("t_c/dt " << spc);
    CHECK(refusal(spec_q(0, 0.01, spc)).empty());
  }

  // A restitution below the lowest the stable damping reaches (--q, or raise
  // --steps-per-contact): refused just past it, accepted just inside and at the quoted --q.
  for (const double spc : {4.7, 5.0, 8.0, 20.0, 50.0}) {
    const double lowest = hertz_lowest_restitution(spc);
    INFO("t_c/dt " << spc << " lowest " << lowest);
    ContactSpec past = spec_q(0, 0.003, spc), inside = past;
    past.restitution = lowest * (1 - 1e-6);
    inside.restitution = lowest * (1 + 1e-9);
    const std::string m = refusal(past);
    CHECK(contains(m, "is below the lowest restitution"));
    CHECK(contains(m, "lower --q to at most"));
    CHECK(contains(m, "raise --steps-per-contact"));
    CHECK(refusal(inside).empty());
    CHECK(refusal(spec_q(number_after(m, "lower --q to at most "), 0.003, spc)).empty());
    std::printf("t_c/dt %g: lowest restitution %.6f\n", spc, lowest);
  }
  CHECK(hertz_lowest_restitution(5) == doctest::Approx(0.8547).epsilon(1e-3));
  CHECK(hertz_lowest_restitution(20) == doctest::Approx(0.0827).epsilon(1e-3));
  // Past ~60 steps per contact the floor: below alpha = 0.01 the dashpot would hold the
  // disks for several t_c.
  CHECK(hertz_lowest_restitution(100) == hertz_lowest_accepted_restitution);
  CHECK(hertz_lowest_restitution(1e5) == hertz_lowest_accepted_restitution);
  {
    ContactSpec spec = spec_q(0, 0.01, 1000);
    spec.restitution = 0.0099;
    const std::string m = refusal(spec);
    CHECK(contains(m, "is below 0.01, the lowest restitution the Hertz law accepts"));
    CHECK(contains(m, "lower --q to at most 0.495"));
    CHECK_FALSE(contains(m, "--steps-per-contact"));  // more steps would not help
    spec.restitution = 0.01;
    CHECK(refusal(spec).empty());
  }
  CHECK_THROWS_AS(hertz_lowest_restitution(4.6), std::invalid_argument);
}

TEST_CASE("the spread warning: where the phase spread is large against the loss, and not elsewhere") {
  struct Case {
    double q, spc;
    bool warns;
  };
  // var(e) / (1 - alpha^2): 0.37 at q = 1e-4 and 5 steps, 0.24 at q = 1e-7 and 20, 2.4e-4 at
  // q = 1e-4 and 20, 3.8e-6 at q = 0.02 and 20; never at alpha = 1 (no loss to compare with).
  for (const Case& cs : {Case{1e-4, 5, true}, Case{1e-7, 20, true}, Case{1e-7, 10, true}, Case{1e-4, 20, false},
                         Case{0.02, 20, false}, Case{0.02, 5, false}, Case{0, 5, false}}) {
    const auto c = HertzSpringDashpot::calibrate(spec_q(cs.q, 0.01, cs.spc));
    INFO("q " << cs.q << " t_c/dt " << cs.spc << " spread fraction " << c.spread_fraction);
    CHECK(c.warning.has_value() == cs.warns);
    CHECK((c.spread_fraction > spread_warning_fraction) == cs.warns);
    if (c.warning) {
      std::printf("%s\n", c.warning->c_str());
      CHECK(contains(*c.warning, "--steps-per-contact"));
      CHECK(contains(*c.warning, "--q"));
      CHECK(contains(*c.warning, "var(e)"));
      CHECK(c.warning->find('\n') == std::string::npos);
    }
  }
}
