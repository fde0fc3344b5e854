// The binary-collision restitution of the calibrated contact law
// (contact/restitution_calibration.hpp): the model of the discrete scheme, its
// independence of the impact speed, its agreement with the real engine, and the specs it
// refuses.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <vector>

#include "support/small_scenes.hpp"

using namespace shaker;
using namespace shaker::testing;

namespace {

constexpr double alphas[] = {0.5, 0.7, 0.9, 0.96, 0.99, 1.0};
constexpr double steps_per_contact[] = {10, 20, 50, 100};
constexpr double contact_times[] = {0.01, 1.0};

// The calibration averages over 1024 phases; 4096 is a different quadrature of the same
// phase average, so agreement is not the calibration checking itself.
constexpr int fine_phases = 4096;

}  // namespace

TEST_CASE("calibrated law gives the requested phase-averaged restitution on a finer phase grid") {
  std::printf("\n%8s %6s %8s %14s %14s %14s %12s %12s\n", "t_c", "alpha", "t_c/dt", "mean", "min", "max",
              "spread", "mean-alpha");
  double worst = 0;
  for (const double tc : contact_times)
    for (const double alpha : alphas)
      for (const double spc : steps_per_contact) {
        const ContactSpec spec{alpha, tc, spc};
        const LinearSpringDashpot law = calibrated_law(spec);
        const PhaseStatistics s = discrete_restitution_over_phases(law, spec.time_step(), fine_phases);
        std::printf("%8.2f %6.2f %8.0f %14.10f %14.10f %14.10f %12.3e %12.3e\n", tc, alpha, spc, s.mean, s.min,
                    s.max, s.spread(), s.mean - alpha);
        INFO("t_c " << tc << " alpha " << alpha << " t_c/dt " << spc << " mean " << s.mean << " min " << s.min
                    << " max " << s.max);
        CHECK(std::abs(s.mean - alpha) < 1e-4);
        CHECK(s.min <= s.mean);
        CHECK(s.mean <= s.max);
        worst = std::max(worst, std::abs(s.mean - alpha));
      }
  std::printf("worst |mean - alpha| over %d phases: %.3e\n", fine_phases, worst);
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
  PeriodicBox engine(EngineSettings{box, law, dt, 0.3, NeighborMethod::cell_list, 10}, p);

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

TEST_CASE("calibrated_law refuses specs out of range or with an unstable time step") {
  auto refused = [](const ContactSpec& spec) {
    INFO("alpha " << spec.restitution << " t_c " << spec.contact_time << " t_c/dt " << spec.steps_per_contact);
    CHECK_THROWS_AS(calibrated_law(spec), std::invalid_argument);
  };
  refused({0.9, 0.01, 2});  // unstable for close-packed disks (header: needs >= 3)
  refused({0.9, 0.01, 1});
  refused({0, 0.01, 20});
  refused({1.2, 0.01, 20});
  refused({-0.5, 0.01, 20});
  refused({0.9, -1, 20});
  refused({0.9, 0, 20});
  refused({0.9, 0.01, 0});
  refused({0.9, 0.01, -5});
  refused({std::nan(""), 0.01, 20});
  CHECK_NOTHROW(calibrated_law({0.9, 0.01, 10}));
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
