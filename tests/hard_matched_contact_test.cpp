// Hard-disk matching of the soft contact (matched_spring_dashpot.hpp): a binary collision
// of the DEM with matched contacts leaves on the exact hard-disk collision's trajectory,
// to the precision the scheme allows, where the plain law trails it by about t_c times the
// approach speed, and takes the hard collision's energy; resting contacts are the plain
// law's. (Ledger, momentum, determinism: engine_properties_test; resume:
// checkpoint_damage_test.)
#include <doctest/doctest.h>

#include <cmath>
#include <cstdio>

#include "support/small_scenes.hpp"

using namespace shaker;
using namespace shaker::testing;

namespace {

// Two disks, the second b across from the first and closing in along x at relative speed
// u, a few steps (and `phase` of one) outside the law's largest reach; as hard disks they
// would touch at t_touch, at x = sqrt(1 - b^2).
struct ApproachingPair {
  Particles disks;
  double t_touch = 0;
};
ApproachingPair approaching_pair(double largest_reach, double dt, double u, double b, double phase) {
  const double x_touch = std::sqrt(1 - b * b);
  const double x0 = x_touch + 1 + largest_reach + (4 + phase) * u * dt;
  ApproachingPair a;
  a.disks.resize(2);
  a.disks.x = {10, 10 + x0};
  a.disks.y = {10, 10 + b};
  a.disks.vx = {u / 2, -u / 2};
  a.disks.vy = {0, 0};
  a.t_touch = (x0 - x_touch) / u;
  return a;
}

struct Outcome {
  double position_error = 0;  // |r_rel(DEM) - r_rel(hard)| after the collision
  double velocity_error = 0;  // |v_rel(DEM) - v_rel(hard)|
};

// Two disks meeting with relative speed u at impact parameter b (in diameters), the first
// contact at phase `phase` of a step, compared at a time well after the collision with the
// exact collision of hard disks of diameter 1 and restitution alpha.
Outcome binary_collision(const SmallScene& scene, double u, double b, double phase) {
  const DemSettings settings = scene.settings(true);
  const double dt = settings.dt;
  // Relative coordinate r = x_2 - x_1, moving at -u along x.
  const ApproachingPair pair = approaching_pair(settings.contact_reach, dt, u, b, phase);
  const double t_hit = pair.t_touch;
  // A contact lasts about t_c and begins at most reach / u before t_hit: at t_end every
  // collision is over, and the comparison is little blurred by the spread of the
  // restitution over contact phases (it grows with the time since the collision).
  const double t_end = t_hit + 2 * scene.contact_time + 4 * dt;
  double t = 0;
  std::vector<double> vx, vy;
  const Particles q = scene.with_law([&](auto law) {
    PeriodicBoxOf<decltype(law)> e(settings, law, pair.disks);
    e.advance_to(t_end);
    t = e.time();
    e.synchronized_velocities(vx, vy);
    return e.particles();
  });
  const auto sep = settings.box.separation(q.x[1] - q.x[0], q.y[1] - q.y[0]);
  // Hard collision: the normal component of the relative velocity is reversed and scaled
  // by alpha, the tangential one kept.
  const double nx = std::sqrt(1 - b * b), ny = b;  // unit normal at contact, from disk 1 to disk 2
  const double alpha = scene.restitution;
  const double vn = -u * nx, vt = -u * -ny;  // relative velocity (-u, 0) on n and t = (-ny, nx)
  const double wn = -alpha * vn, wt = vt;
  const double wx = wn * nx - wt * ny, wy = wn * ny + wt * nx;
  const double hx = nx + wx * (t - t_hit), hy = ny + wy * (t - t_hit);
  Outcome o;
  o.position_error = std::hypot(sep.dx - hx, sep.dy - hy);
  o.velocity_error = std::hypot(vx[1] - vx[0] - wx, vy[1] - vy[0] - wy);
  return o;
}

}  // namespace

// The exact hard collision is the reference. The plain law trails it by about t_c u (a
// soft disk acts as a smaller hard disk); matching removes that first order in t_c, in the
// position and (for oblique impacts, where the pair turns while in contact) in the
// velocity. What is left: the restitution's spread over contact phases (head-on), and a
// second order in t_c (oblique).
TEST_CASE("a matched binary collision leaves on the hard disks' trajectory") {
  const double u = 1.3;
  struct Worst {
    double position = 0, velocity = 0;
  };
  auto worst_over_phases = [&](const SmallScene& scene, double b) {
    Worst w;
    for (const double phase : {0.1, 0.37, 0.62, 0.9}) {
      const Outcome o = binary_collision(scene, u, b, phase);
      w.position = std::max(w.position, o.position_error / u);
      w.velocity = std::max(w.velocity, o.velocity_error / u);
    }
    return w;
  };
  for (const double restitution : {1.0, 0.96, 0.8}) {
    for (const double b : {0.0, 0.5, 0.8}) {
      Worst matched_at[3];
      double plain_position_at[3];
      const double tcs[3] = {0.02, 0.08, 0.16};
      for (int k = 0; k < 3; ++k) {
        SmallScene plain{.restitution = restitution, .contact_time = tcs[k]};
        SmallScene matched = plain;
        matched.matched_up_to_speed = 8;
        const PhaseStatistics e = phase_averaged_restitution(plain.law(), plain.contact().time_step());
        const double scheme_spread = e.spread() + std::abs(e.mean - restitution);
        const Worst p = worst_over_phases(plain, b), m = worst_over_phases(matched, b);
        matched_at[k] = m;
        plain_position_at[k] = p.position;
        std::printf("t_c %.2f alpha %.2f b %.1f: position error / u: plain %.3e matched %.3e; velocity error / u: "
                    "plain %.3e matched %.3e (restitution spread %.2e)\n",
                    tcs[k], restitution, b, p.position, m.position, p.velocity, m.velocity, scheme_spread);
        CAPTURE(tcs[k]);
        CAPTURE(restitution);
        CAPTURE(b);
        CHECK(p.position > 0.5 * tcs[k]);  // the lag matching removes: about t_c u
        if (b == 0) {
          CHECK(m.position < 0.05 * p.position);
          CHECK(m.velocity <= scheme_spread + 1e-12);
        } else {
          CHECK(m.position < 0.15 * p.position);
          CHECK(m.velocity < 0.15 * p.velocity + scheme_spread);
        }
      }
      // Oblique: halving t_c halves the plain error (first order) and, near elastic,
      // quarters the matched one (second order). The reach that matches the normal motion
      // matches the pair's turn while in contact only at alpha = 1 (reach = e t_c / (1 + e)
      // against t_c / 2 for the turn): a first order in (1 - alpha) t_c is left, which at
      // alpha = 0.8 shows.
      if (b > 0) {
        CHECK(plain_position_at[2] / plain_position_at[1] < 2.5);
        if (restitution >= 0.96) CHECK(matched_at[2].position / matched_at[1].position > 3.2);
      }
    }
  }
}

// The energy a collision takes, over impact parameters b uniform in [0, 1) (the flux of a
// 2D gas) and contact phases, against the hard collision's (1 - alpha^2) of the normal
// kinetic energy at touching. A matched contact begins where an oblique pair closes in
// faster, so its dashpot is scaled down to the hard loss
// (MatchedSpringDashpot::damping_scale); without the scale it took 3% too much at t_c = 0.16, which cooled
// the driven gas by about as much. What is left is the turn of the pair in contact (its
// centrifugal push shortens the compression), which the plain law shows alone.
TEST_CASE("a matched collision takes the hard collision's energy, over impact parameters") {
  for (const double tc : {0.02, 0.08, 0.16}) {
    double ratio[2];
    for (const bool matched : {false, true}) {
      SmallScene scene{.restitution = 0.96, .contact_time = tc};
      if (matched) scene.matched_up_to_speed = 8;
      const DemSettings settings = scene.settings(true);
      double loss = 0, hard = 0;
      const int impacts = 40, phases = 8;
      for (int ib = 0; ib < impacts; ++ib) {
        const double b = (ib + 0.5) / impacts, u = 1, dt = settings.dt;
        for (int ip = 0; ip < phases; ++ip) {
          const double phase = (ip + 0.5) / phases;
          const ApproachingPair pair = approaching_pair(settings.contact_reach, dt, u, b, phase);
          std::vector<double> vx, vy;
          scene.with_law([&](auto law) {
            PeriodicBoxOf<decltype(law)> e(settings, law, pair.disks);
            e.advance_to(pair.t_touch + 3 * tc);
            e.synchronized_velocities(vx, vy);
          });
          const double w2 = (vx[1] - vx[0]) * (vx[1] - vx[0]) + (vy[1] - vy[0]) * (vy[1] - vy[0]);
          loss += 0.25 * (u * u - w2);  // reduced mass 1/2
          hard += 0.25 * (1 - scene.restitution * scene.restitution) * u * u * (1 - b * b);
        }
      }
      ratio[matched] = loss / hard;
    }
    std::printf("t_c %.2f: energy taken / hard collision's: plain %.4f, matched %.4f\n", tc, ratio[0], ratio[1]);
    CAPTURE(tc);
    CHECK(std::abs(ratio[1] - 1) < 0.01);
    if (tc >= 0.08) CHECK(std::abs(ratio[1] - 1) < std::abs(ratio[0] - 1));
  }
}

// An elastic contact of the continuous-time law lasts exactly t_c, half a period, and its
// outgoing trajectory trails the hard one by u t_c: the reach is t_c / 2 per unit speed.
// The scheme at many steps per contact converges to it.
TEST_CASE("the reach per unit speed of an elastic contact is t_c / 2") {
  for (const double tc : {0.01, 0.16}) {
    const ContactSpec spec{1, tc, 400, 4};
    const MatchedSpringDashpot law = MatchedSpringDashpot::calibrate(spec).law;
    CAPTURE(tc);
    CHECK(law.reach_per_speed == doctest::Approx(tc / 2).epsilon(2e-3));
    CHECK(law.reach_limit == doctest::Approx(4 * law.reach_per_speed));
    CHECK(law.reach(-1) == 0);   // separating: no reach
    CHECK(law.reach(100) == law.reach_limit);
  }
  // The linear law has none.
  CHECK(calibrated_law({0.96, 0.02, 20}).largest_reach() == 0);
}

// Disks resting on each other (approach speed zero) are the plain law's: a pair pressed
// together at rest, with no relative velocity, feels the same force either way.
TEST_CASE("a resting contact is the plain law's") {
  SmallScene plain{.restitution = 0.96, .contact_time = 0.16};
  SmallScene matched = plain;
  matched.matched_up_to_speed = 8;
  Particles p;
  p.resize(2);
  p.x = {10, 10.99};
  p.y = {10, 10};
  const PeriodicBox a(plain.settings(true), plain.law(), p);
  const PeriodicBoxOf<MatchedSpringDashpot> m(matched.settings(true), matched.matched_law(), p);
  CHECK(a.particles().fx[0] != 0);
  CHECK(m.particles().fx[0] == a.particles().fx[0]);
  CHECK(m.particles().fx[1] == a.particles().fx[1]);
}
