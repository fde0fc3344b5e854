// The binary-collision restitution of the calibrated contact law
// (contact/restitution_calibration.hpp): the model of the discrete scheme, its
// independence of the impact speed, its agreement with the real engine, and the specs it
// refuses.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "support/small_scenes.hpp"

using namespace shaker;
using namespace shaker::testing;

namespace {

constexpr double alphas[] = {0.5, 0.7, 0.9, 0.96, 0.99, 1.0};
constexpr double steps_per_contact[] = {10, 20, 50, 100};
constexpr double contact_times[] = {0.01, 1.0};

// The calibration integrates e(phase) exactly, piece by piece; midpoint samples at 4096
// phases are a different quadrature of the same average, so agreement is not the
// calibration checking itself.
constexpr int fine_phases = 4096;
constexpr double mu = 0.5;  // reduced mass of two unit disks

// The damping at which the close-packed step map reaches spectral radius 1 (header).
double stability_limit(const LinearSpringDashpot& law, double dt) {
  return (2 - 1.5 * law.stiffness * dt * dt / mu) * mu / (3 * dt);
}

}  // namespace

TEST_CASE("calibrated law loses the requested energy per collision, checked on a finer phase grid") {
  // Calibrated: the exact phase average <e^2> = alpha^2. Checked twice: with the exact
  // average, and with midpoint samples at 4096 phases, an independent quadrature whose
  // error (kinks of e(phase), ~h^2 times the slope jump) is what the second tolerance allows.
  std::printf("\n%8s %6s %8s %14s %14s %14s %12s %12s %12s\n", "t_c", "alpha", "t_c/dt", "mean", "min", "max",
              "spread", "loss/target-1", "sampled");
  double worst = 0;
  for (const double tc : contact_times)
    for (const double alpha : alphas)
      for (const double spc : steps_per_contact) {
        const ContactSpec spec{alpha, tc, spc};
        const Calibration c = calibrate(spec);
        const PhaseStatistics s = phase_averaged_restitution(c.law, spec.time_step());
        const PhaseStatistics fine = discrete_restitution_over_phases(c.law, spec.time_step(), fine_phases);
        const double target = 1 - alpha * alpha, loss = 1 - s.mean_square, sampled = 1 - fine.mean_square;
        const double rel = target > 0 ? loss / target - 1 : loss;
        const double rel_sampled = target > 0 ? sampled / target - 1 : sampled;
        std::printf("%8.2f %6.2f %8.0f %14.10f %14.10f %14.10f %12.3e %12.3e %12.3e\n", tc, alpha, spc, s.mean, s.min,
                    s.max, s.spread(), rel, rel_sampled);
        INFO("t_c " << tc << " alpha " << alpha << " t_c/dt " << spc << " mean " << s.mean << " <e^2> "
                    << s.mean_square << " sampled <e^2> " << fine.mean_square);
        if (alpha < 1) {
          CHECK(std::abs(rel) < 1e-9);
          CHECK(std::abs(rel_sampled) < 1e-5);
        } else {
          CHECK(std::abs(loss) < 1e-12);
          CHECK(std::abs(sampled) < 1e-7);
        }
        // With <e^2> = alpha^2, <e>^2 = alpha^2 - var(e): <e> sits below alpha by exactly
        // var / (alpha + <e>), and by no more than the calibration's report says.
        CHECK(s.mean <= alpha + 1e-12);
        CHECK(std::abs((alpha - s.mean) - s.variance() / (alpha + s.mean)) < 1e-12);
        CHECK(s.min <= s.mean);
        CHECK(s.mean <= s.max);
        CHECK(c.restitution.mean_square == s.mean_square);
        worst = std::max(worst, std::abs(rel_sampled));
      }
  std::printf("worst |loss/target - 1| over %d sampled phases: %.3e\n", fine_phases, worst);
}

TEST_CASE("textbook spring-dashpot coefficients miss the requested restitution, hence the calibration") {
  // Schafer, Dippel & Wolf (1996): alpha = exp(-beta t_c) holds only for an unclamped
  // contact lasting exactly t_c; the clamp ends the contact early and returns more energy.
  for (const double spc : steps_per_contact) {
    const ContactSpec spec{0.5, 0.01, spc};
    const PhaseStatistics s =
        discrete_restitution_over_phases(continuous_time_law(0.5, spec.contact_time), spec.time_step(), fine_phases);
    std::printf("textbook law, alpha 0.5, t_c/dt %3.0f: mean restitution %.6f\n", spc, s.mean);
    INFO("t_c/dt " << spc << " mean " << s.mean);
    CHECK(s.mean > 0.52);
  }
}

TEST_CASE("discrete restitution does not depend on the impact speed") {
  // The step map is linear and homogeneous in (gap, velocity) and the clamp is scale
  // invariant, so every trajectory is the v = 1 trajectory scaled by v.
  for (const double alpha : {0.5, 0.9, 0.99})
    for (const double spc : {10.0, 50.0}) {
      const ContactSpec spec{alpha, 0.01, spc};
      const LinearSpringDashpot law = calibrated_law(spec);
      const double dt = spec.time_step();
      for (const double phase : {0.0, 0.13, 0.5, 0.77, 0.999}) {
        const double ref = discrete_restitution(law, dt, phase, 1.0);
        for (const double v : {0.01, 0.1, 1.0, 10.0}) {
          const double e = discrete_restitution(law, dt, phase, v);
          INFO("alpha " << alpha << " t_c/dt " << spc << " phase " << phase << " v " << v << " e " << e << " e(v=1) "
                        << ref);
          CHECK(std::abs(e - ref) <= 1e-9 * std::abs(ref));
        }
      }
    }
}

namespace {

struct EngineCollision {
  double restitution = 0;
  std::uint64_t contacts_begun = 0;
  std::uint64_t steps = 0;
  bool separated = false;
};

// Two disks head-on along x at approach speed 1, the gap at the first position being
// phase * dt, so that the next drift is the first overlapping position, exactly as in
// discrete_restitution (whose gap before the first contact step is phase * v * dt).
EngineCollision collide_in_engine(const LinearSpringDashpot& law, double dt, double phase) {
  const Box box{40, 40, true};
  Particles p;
  p.resize(2);
  const double centre = 20, separation = 1 + phase * dt;
  p.x = {centre - 0.5 * separation, centre + 0.5 * separation};
  p.y = {20, 20};
  p.vx = {0.5, -0.5};
  p.vy = {0, 0};
  PeriodicBox engine(DemSettings{.box = box, .dt = dt, .skin = 0.3}, law, p);

  auto distance2 = [&] {
    const Particles& q = engine.particles();
    return squared_distance(q, box, 0, 1);
  };
  // Before the contact the first half kick sees f = 0, so it does not matter.
  bool separated = false;
  for (int k = 0; k < 100000 && !separated; ++k) {
    engine.step();
    separated = engine.ledger().pairs.contacts_begun >= 1 && distance2() > 1;
  }
  const Particles& q = engine.particles();
  // Reordering may swap the indices; the ids say which disk started on the left.
  const std::size_t left = q.id[0] == 0 ? 0 : 1, right = 1 - left;
  // Free flight after the contact: the half-step velocity is the velocity.
  return {q.vx[right] - q.vx[left], engine.ledger().pairs.contacts_begun, engine.steps(), separated};
}

}  // namespace

TEST_CASE("a head-on collision in the engine has the restitution of the discrete model") {
  double worst = 0;
  for (const double alpha : {0.5, 0.9})
    for (const double spc : {10.0, 50.0})
      for (const double tc : {0.01, 1.0}) {
        const ContactSpec spec{alpha, tc, spc};
        const LinearSpringDashpot law = calibrated_law(spec);
        const double dt = spec.time_step();
        for (const double phase : {0.02, 0.25, 0.5, 0.61, 0.9, 0.98}) {
          const EngineCollision c = collide_in_engine(law, dt, phase);
          const double model = discrete_restitution(law, dt, phase);
          INFO("alpha " << alpha << " t_c " << tc << " t_c/dt " << spc << " phase " << phase << " engine "
                        << c.restitution << " model " << model << " after " << c.steps << " steps");
          CHECK(c.separated);
          CHECK(c.contacts_begun == 1);
          CHECK(c.restitution > 0);
          CHECK(std::abs(c.restitution - model) < 1e-9);
          worst = std::max(worst, std::abs(c.restitution - model));
        }
      }
  std::printf("engine vs discrete model, 48 collisions: worst |e_engine - e_model| = %.3e\n", worst);
}

TEST_CASE("a collision in the engine resolves the restitution's dependence on the phase") {
  // The engine must reproduce the model's phase dependence, not only its mean: the spread
  // over phases is far above the 1e-9 agreement required above.
  const ContactSpec spec{0.5, 0.01, 10};
  const LinearSpringDashpot law = calibrated_law(spec);
  const PhaseStatistics s = discrete_restitution_over_phases(law, spec.time_step(), 256);
  INFO("spread " << s.spread());
  CHECK(s.spread() > 1e-4);
  double lo = 1e300, hi = -1e300;
  for (const double phase : {0.02, 0.25, 0.5, 0.61, 0.9, 0.98}) {
    const double e = collide_in_engine(law, spec.time_step(), phase).restitution;
    lo = std::min(lo, e);
    hi = std::max(hi, e);
  }
  CHECK(hi - lo > 1e-6);
}

TEST_CASE("calibrated_law refuses specs out of range or with an unstable time step, naming the flag") {
  auto refused = [](const ContactSpec& spec, const char* flag, const char* words = "") {
    INFO("alpha " << spec.restitution << " t_c " << spec.contact_time << " t_c/dt " << spec.steps_per_contact);
    std::string message;
    try {
      calibrated_law(spec);
    } catch (const std::invalid_argument& e) {
      message = e.what();
    }
    INFO("message: " << message);
    CHECK(message.find(flag) != std::string::npos);
    CHECK(message.find(words) != std::string::npos);
    CHECK(message.find('\n') == std::string::npos);
  };
  // The command line's bad-input test greps "steps per contact 2".
  refused({0.9, 0.01, 2}, "--steps-per-contact", "steps per contact 2 gives an unstable time step");
  refused({0.9, 0.01, 1}, "--steps-per-contact", "needs at least 2.76");
  refused({1, 0.01, 2.7}, "--steps-per-contact", "at any restitution");
  // Stable, but the damping the stability allows cannot undo the undamped gain.
  refused({1, 0.01, 2.74}, "--steps-per-contact", "even an elastic gas heats");
  CHECK_NOTHROW(calibrated_law({1, 0.01, 2.77}));
  refused({0, 0.01, 20}, "--q");
  refused({1.2, 0.01, 20}, "--q");
  refused({-0.5, 0.01, 20}, "--q");
  refused({0.9, -1, 20}, "--tc");
  refused({0.9, 0, 20}, "--tc");
  refused({0.9, std::numeric_limits<double>::infinity(), 20}, "--tc");
  refused({0.9, 0.01, 0}, "--steps-per-contact");
  refused({0.9, 0.01, -5}, "--steps-per-contact");
  refused({0.9, 0.01, std::nan("")}, "--steps-per-contact");
  refused({0.9, 0.01, std::numeric_limits<double>::infinity()}, "--steps-per-contact");
  refused({0.9, 0.01, 2 * max_steps_per_contact}, "--steps-per-contact", "is above");
  refused({std::nan(""), 0.01, 20}, "--q");
  // At 3 steps per contact a restitution of 0.8 needs a spring so stiff, and damping so
  // strong, that the close-packed map goes unstable first.
  refused({0.8, 0.01, 3}, "--steps-per-contact", "--q 0.1 (restitution 0.8) is below the lowest restitution");
  CHECK_NOTHROW(calibrated_law({0.9, 0.01, 10}));
  CHECK_NOTHROW(calibrated_law({0.9, 0.01, max_steps_per_contact}));
}

TEST_CASE("the calibrated step map is stable for t_c/dt from 10 to 100") {
  // Close-packed factor 3 (the highest normal mode of a triangular packing, see the
  // header) is what the engine must survive; 1 is the binary contact. alpha = 1 is
  // undamped velocity Verlet, whose map has determinant 1: |eigenvalue| = 1 up to rounding.
  for (int spc = 10; spc <= 100; ++spc)
    for (const double alpha : {0.5, 0.96, 1.0}) {
      if (alpha == 0.96 && spc % 10 != 0) continue;  // keeps the run short
      const ContactSpec spec{alpha, 0.01, static_cast<double>(spc)};
      const LinearSpringDashpot law = calibrated_law(spec);
      for (const double cluster : {1.0, 3.0}) {
        const double rho = step_map_spectral_radius(law, spec.time_step(), cluster);
        INFO("alpha " << alpha << " t_c/dt " << spc << " cluster factor " << cluster << " radius " << rho);
        if (alpha < 1)
          CHECK(rho < 1);
        else
          CHECK(rho <= 1 + 1e-12);
      }
    }
}

TEST_CASE("the exact phase average agrees with midpoint samples to their quadrature error") {
  // e(phase) is continuous and piecewise linear, with a steep piece ~0.4/(t_c/dt) wide, so
  // the midpoint rule with P phases errs by O(P^-2) times its slope jumps (the constant
  // depends on where the kinks fall between samples): 65536 phases must agree to ~1e-10,
  // and the samples' min/max must lie inside the exact ones, within a sample's reach.
  constexpr int finest = 65536;
  std::printf("\n%6s %6s %10s %14s %12s %12s %12s\n", "t_c/dt", "alpha", "gamma/cal", "<e^2> exact", "diff 1024",
              "diff 4096", "diff 65536");
  for (const double spc : {3.0, 4.0, 10.0, 20.0, 50.0})
    for (const double alpha : {1.0, 0.9, 0.5})
      for (const double scale : {0.0, 1.0}) {
        const ContactSpec spec{alpha, 0.01, spc};
        LinearSpringDashpot law;
        try {
          law = calibrated_law(spec);
        } catch (const std::invalid_argument&) {
          law = continuous_time_law(alpha, spec.contact_time);  // 3 steps: the textbook damping then
        }
        law.damping *= scale;
        const double dt = spec.time_step();
        const PhaseStatistics exact = phase_averaged_restitution(law, dt);
        const PhaseStatistics coarse = discrete_restitution_over_phases(law, dt, 1024);
        const PhaseStatistics fine = discrete_restitution_over_phases(law, dt, fine_phases);
        const PhaseStatistics finer = discrete_restitution_over_phases(law, dt, finest);
        const double d1 = coarse.mean_square - exact.mean_square, d4 = fine.mean_square - exact.mean_square,
                     d64 = finer.mean_square - exact.mean_square;
        std::printf("%6.0f %6.2f %10.0f %14.10f %12.3e %12.3e %12.3e\n", spc, alpha, scale, exact.mean_square, d1, d4,
                    d64);
        INFO("t_c/dt " << spc << " alpha " << alpha << " damping " << law.damping << " exact " << exact.mean_square
                       << " 1024 " << coarse.mean_square << " 4096 " << fine.mean_square);
        CHECK(std::abs(d4) < 2e-8);
        CHECK(std::abs(d64) < 1e-10);
        CHECK(std::abs(finer.mean - exact.mean) < 1e-10);
        CHECK(finer.min >= exact.min - 1e-12);
        CHECK(finer.max <= exact.max + 1e-12);
        CHECK(finer.min - exact.min <= exact.spread() * 2 * spc / finest + 1e-12);
        CHECK(exact.max - finer.max <= exact.spread() * 2 * spc / finest + 1e-12);
      }
}

TEST_CASE("every phase's restitution falls with the damping up to the stability limit, where the bracket ends") {
  // The calibration bisects <e^2>(gamma) on [0, stability limit]; one root needs e to fall
  // with gamma there. Checked phase by phase, with the engine's own stepping.
  int checks = 0, rises = 0;
  double smallest_gap = 1;  // stability limit to the turn of <e^2>, in gamma dt / mu
  for (const double spc : {3.0, 3.5, 4.0, 5.0, 10.0, 20.0, 100.0, 1000.0})
    for (const double alpha : {1.0, 0.9, 0.5, 0.1, 0.01}) {
      const LinearSpringDashpot law = continuous_time_law(alpha, 1.0);
      const double dt = 1.0 / spc, limit = stability_limit(law, dt);
      if (!(limit > 0)) continue;
      INFO("t_c/dt " << spc << " alpha " << alpha);
      // The limit is where the close-packed map's spectral radius reaches 1.
      CHECK(step_map_spectral_radius({law.stiffness, 0.999 * limit}, dt, 3) <= 1);
      CHECK(step_map_spectral_radius({law.stiffness, 1.001 * limit}, dt, 3) > 1);
      const int grid = spc >= 1000 ? 40 : 200;
      for (const double phase : {0.0, 0.03, 0.29, 0.5, 0.77, 0.99}) {
        double previous = 1e300;
        for (int i = 0; i <= grid; ++i) {
          const double e = discrete_restitution({law.stiffness, limit * i / grid}, dt, phase);
          ++checks;
          if (e > previous) ++rises;
          previous = e;
        }
      }
      // Past the limit <e^2> still falls for a while, then turns, at or before
      // gamma dt / mu = 1.
      double previous = 1e300, turn = 0;
      for (int i = 0; i <= 300 && turn == 0; ++i) {
        const double y = 1.5 * i / 300;
        const double s = phase_averaged_restitution({law.stiffness, y * mu / dt}, dt).mean_square;
        if (s > previous) turn = y;
        previous = s;
      }
      CHECK(turn > 0);
      CHECK(turn <= 1.0 + 1.5 / 300);
      smallest_gap = std::min(smallest_gap, turn - limit * dt / mu);
    }
  std::printf("%d (phase, damping) points, %d rises; the turn of <e^2> comes at least %.3f (in gamma dt / mu) "
              "after the stability limit\n",
              checks, rises, smallest_gap);
  CHECK(rises == 0);
  CHECK(smallest_gap > 0.1);
}

TEST_CASE("from gamma dt / mu = 1 on, every phase leaves after the first kick, so e rises with gamma") {
  // The closed form behind the bracket: e = gamma dt / mu - 1 + (1 - phase) k dt^2 / mu.
  for (const double spc : {3.0, 10.0, 100.0})
    for (const double alpha : {1.0, 0.5})
      for (const double y : {1.0, 1.2, 2.0})
        for (const double phase : {0.0, 0.4, 0.9}) {
          const LinearSpringDashpot textbook = continuous_time_law(alpha, 1.0);
          const double dt = 1.0 / spc;
          const LinearSpringDashpot law{textbook.stiffness, y * mu / dt};
          const double expected = y - 1 + (1 - phase) * law.stiffness * dt * dt / mu;
          const double e = discrete_restitution(law, dt, phase);
          INFO("t_c/dt " << spc << " alpha " << alpha << " gamma dt/mu " << y << " phase " << phase << " e " << e);
          CHECK(std::abs(e - expected) < 1e-12);
        }
}

TEST_CASE("a restitution is accepted exactly when it is at least lowest_restitution") {
  // The refusal's message quotes lowest_restitution; acceptance must be monotonic in alpha
  // for that figure to mean anything, and it must not depend on t_c.
  for (const double spc : {3.0, 4.0, 10.0, 20.0, 100.0}) {
    const double lowest = lowest_restitution(spc);
    int disagreements = 0;
    for (int i = 0; i <= 200; ++i) {
      const double alpha = std::exp(-12.0 * i / 200);
      for (const double tc : {0.01, 1.0}) {
        bool accepted = true;
        try {
          calibrated_law({alpha, tc, spc});
        } catch (const std::invalid_argument&) {
          accepted = false;
        }
        if (accepted != (alpha >= lowest)) ++disagreements;
      }
    }
    std::printf("t_c/dt %5.0f: lowest restitution %.6f (--q up to %.6f)\n", spc, lowest, (1 - lowest) / 2);
    INFO("t_c/dt " << spc << " lowest " << lowest);
    CHECK(disagreements == 0);
    CHECK_NOTHROW(calibrated_law({lowest * (1 + 1e-9), 0.02, spc}));
    CHECK_THROWS_AS(calibrated_law({lowest * (1 - 1e-6), 0.02, spc}), std::invalid_argument);
  }
  CHECK_THROWS_AS(lowest_restitution(2), std::invalid_argument);
}
