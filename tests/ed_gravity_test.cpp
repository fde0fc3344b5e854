// The event-driven engine under uniform gravity (FallingEdEngine): the quadratic flight
// against planes, a lone disk against the exact map of its parabolas and bounces, a disk
// at rest on the floor, the energy books with the work of gravity, a saved state, the
// fall along the periodic x as a boost, and the barometric profile above a thermal wall
// (with the DEM's beside it).
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <functional>
#include <stdexcept>
#include <vector>

#include "shaker/ed/ed_engine.hpp"
#include "shaker/ed/free_flight.hpp"
#include "shaker/init/initial_state.hpp"
#include "support/small_scenes.hpp"
#include "support/statistics.hpp"

using namespace shaker;

namespace {

Particles one_disk(double x, double y, double vx, double vy) {
  Particles p;
  p.resize(1);
  p.x = {x};
  p.y = {y};
  p.vx = {vx};
  p.vy = {vy};
  return p;
}

EdSettings falling_settings(double lx, double ly, UniformGravity g, AnyWallRule bottom = SpecularRule{}) {
  EdSettings s;
  s.box = {lx, ly, false};
  s.bottom_rule = bottom;
  s.gravity = g;
  return s;
}

double kinetic_energy(const Particles& p) {
  double k = 0;
  for (std::size_t i = 0; i < p.size(); ++i) k += 0.5 * (p.vx[i] * p.vx[i] + p.vy[i] * p.vy[i]);
  return k;
}

bool bitwise_equal(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
}

// A lone disk under g = (gx, gy), gy < 0, over the floor's contact plane y = 0.5: the
// exact map, bounce by bounce, with the floor's outgoing speed given by `bounce(k, u)`
// for its k-th hit at incoming speed u.
struct ExactBounces {
  double x0, y0, vx0, vy0, gx, gy;
  std::function<double(std::uint64_t, double)> bounce;

  struct State {
    double x, y, vx, vy;
    std::uint64_t hits;
  };
  State at(double t) const {
    const double a = -gy;  // the pull into the floor
    double start = 0, y = y0, vy = vy0;
    std::uint64_t hits = 0;
    for (;;) {
      // y + vy s - a s^2 / 2 = 0.5: the positive root
      const double h = y - 0.5;
      const double land = (vy + std::sqrt(vy * vy + 2 * a * h)) / a;
      if (start + land > t) break;
      const double incoming = std::sqrt(vy * vy + 2 * a * h);
      start += land;
      y = 0.5;
      vy = bounce(hits++, incoming);
    }
    const double s = t - start;
    return {x0 + vx0 * t + 0.5 * gx * t * t, y + vy * s - 0.5 * a * s * s, vx0 + gx * t, vy - a * s, hits};
  }
};

// Checks a lone falling disk against `exact` at times up to t_end, and closes its books.
void check_lone_disk(FallingEdEngine& e, const ExactBounces& exact, double lx, double t_end, std::uint64_t min_hits) {
  const double k0 = kinetic_energy(e.particles());
  double worst = 0;
  ExactBounces::State want{};
  for (double t = 0.37; t <= t_end; t += 0.37) {
    e.advance_to(t);
    want = exact.at(t);
    const Particles& p = e.particles();
    const double dx = Box::minimum_image(p.x[0] - Box::wrap(want.x, lx), lx);
    // Relative to the size of the coordinates (x is unwrapped in the map).
    worst = std::max({worst, std::abs(dx) / std::max(1.0, std::abs(want.x)), std::abs(p.y[0] - want.y) / p.y[0],
                      std::abs(p.vx[0] - want.vx) / std::max(1.0, std::abs(want.vx)),
                      std::abs(p.vy[0] - want.vy) / std::max(1.0, std::abs(want.vy))});
  }
  const Ledger& l = e.ledger();
  std::printf("lone falling disk to t = %g: %llu floor hits, largest relative difference from the exact map %.2e\n",
              t_end, (unsigned long long)l.bottom_wall_hits, worst);
  CHECK(l.bottom_wall_hits == want.hits);
  CHECK(l.bottom_wall_hits >= min_hits);
  CHECK(worst < 1e-12);
  // Kinetic energy: what the floor gave plus the work of gravity.
  const double k = kinetic_energy(e.particles());
  CHECK(std::abs(k - (k0 + l.bottom_wall_injected + l.body_force_work)) < 1e-11 * std::max(1.0, k));
}

// Height distribution of a gas in a column of hard disks in local equilibrium: the local
// density approximation with Henderson's equation of state, p = n T (1 + 2 phi g2(phi)),
// phi = n pi / 4, integrated up dp/dy = -n g from the floor's contact plane to the lid's
// and normalised to n_disks. Returns the mean height of the centres above the floor's
// contact plane. At the test's densities (phi < 0.01 at the floor) it differs from the
// ideal barometric law by a few per cent, more than the error bars.
double hard_disk_mean_height(double n_disks, double lx, double ly, double g, double temperature) {
  const double height = ly - 1;
  auto pressure_slope = [&](double n) {  // dp/dn / T
    const double phi = n * 3.141592653589793 / 4, dphi = 1e-7;
    auto z = [](double f) { return f * (1 + 2 * f * testing::henderson_g2(f)); };  // p / T in units of 4 / pi
    return (z(phi + dphi) - z(phi - dphi)) / (2 * dphi);
  };
  auto profile = [&](double n_floor, double& count, double& moment) {
    const int steps = 4000;
    const double dy = height / steps;
    auto slope = [&](double n) { return -n * g / (temperature * pressure_slope(n)); };
    double n = n_floor;
    count = moment = 0;
    for (int k = 0; k < steps; ++k) {
      const double h = k * dy;
      // Simpson over the step, RK4 for n.
      const double k1 = slope(n), k2 = slope(n + 0.5 * dy * k1), k3 = slope(n + 0.5 * dy * k2), k4 = slope(n + dy * k3);
      const double n_mid = n + 0.5 * dy * (k1 + k2) / 2, n_end = n + dy * (k1 + 2 * k2 + 2 * k3 + k4) / 6;
      count += lx * dy * (n + 4 * n_mid + n_end) / 6;
      moment += lx * dy * (h * n + 4 * (h + 0.5 * dy) * n_mid + (h + dy) * n_end) / 6;
      n = n_end;
    }
  };
  double lo = 0, hi = 1;
  double count = 0, moment = 0;
  for (int it = 0; it < 100; ++it) {
    const double mid = 0.5 * (lo + hi);
    profile(mid, count, moment);
    (count < n_disks ? lo : hi) = mid;
  }
  profile(0.5 * (lo + hi), count, moment);
  return moment / count;
}

// The barometric column: elastic disks above a thermal floor at T = 1 under an elastic
// lid, dilute, scale height T / g = 20 in a box 60 high.
struct Column {
  std::size_t n = 40;
  double lx = 400, ly = 60, g = 0.05;
  double equilibrate = 500, sample_every = 10;
  int blocks = 20;
};

// Mean height above the floor's contact plane over `blocks` blocks of samples taken by
// `sample(t)`, each sample the gas's mean height at t.
testing::MeanErr block_mean_height(const Column& c, double t_end, const std::function<double(double)>& sample) {
  const double span = (t_end - c.equilibrate) / c.blocks;
  std::vector<double> means;
  for (int b = 0; b < c.blocks; ++b) {
    double sum = 0;
    int samples = 0;
    for (double t = c.equilibrate + b * span + c.sample_every; t <= c.equilibrate + (b + 1) * span + 1e-9;
         t += c.sample_every, ++samples)
      sum += sample(t);
    means.push_back(sum / samples);
  }
  return testing::mean_err(means);
}

double mean_height(const Particles& p) {
  double h = 0;
  for (const double y : p.y) h += (y - 0.5) / p.size();
  return h;
}

}  // namespace

TEST_CASE("free flight under gravity: arrival at a plane and cell exits from the quadratic") {
  using ed::accelerated_arrival_time;
  using ed::never;
  CHECK(accelerated_arrival_time(1, 0, 2) == doctest::Approx(1));      // falls from rest: sqrt(2 d / a)
  CHECK(accelerated_arrival_time(0, -1, 2) == doctest::Approx(1));     // leaves, comes back after 2 u / a
  CHECK(accelerated_arrival_time(-1e-15, -1, 2) == doctest::Approx(1));  // a hair past: the whole arc
  CHECK(accelerated_arrival_time(1, 1, -1) == never);                  // turns back before the plane
  CHECK(accelerated_arrival_time(0.5, 1, -1) == doctest::Approx(1));   // grazes it at the top of the arc
  CHECK(accelerated_arrival_time(2, 4, 0) == 0.5);                     // no pull: the straight line
  CHECK(accelerated_arrival_time(0, -1, -2) == never);                 // leaves, pushed away
  CHECK(accelerated_arrival_time(0, 0, 2) == 0);                       // at rest on it, pulled in: now
  // Approaching fast with a weak pull: no cancellation, the straight line's time to 1e-12.
  CHECK(accelerated_arrival_time(1, 1e8, 1e-3) == doctest::Approx(1e-8).epsilon(1e-12));
  // In the unit cell, thrown up under a strong gravity: it turns and leaves through the floor.
  const ed::CellExit up = ed::accelerated_cell_exit(0.5, 0.5, 0, 1, 0, -10, 0, 1, 0, 1, true, true);
  CHECK(up.axis == 1);
  CHECK(up.direction == -1);
  CHECK(up.time == doctest::Approx((1 + std::sqrt(11.0)) / 10));
  // The same with the floor a wall: no exit through it, and none through the top either.
  CHECK(ed::accelerated_cell_exit(0.5, 0.5, 0, 1, 0, -10, 0, 1, 0, 1, false, true).time == never);
  // Drifting right while pushed left: out through the left side.
  const ed::CellExit back = ed::accelerated_cell_exit(0.5, 0.5, 0.1, 0, -1, 0, 0, 1, 0, 1, true, true);
  CHECK(back.axis == 0);
  CHECK(back.direction == -1);
  CHECK(back.time == doctest::Approx(0.1 + std::sqrt(0.01 + 1)));
}

TEST_CASE("a lone disk flies the exact parabolas and bounces of the map: elastic and thermal floor") {
  const double lx = 10, ly = 60;
  const UniformGravity g{0.02, -0.5};
  SUBCASE("elastic floor") {
    FallingEdEngine e(falling_settings(lx, ly, g), one_disk(3, 10, 0.4, 1.5));
    const ExactBounces exact{3, 10, 0.4, 1.5, g.gx, g.gy, [](std::uint64_t, double u) { return u; }};
    check_lone_disk(e, exact, lx, 80, 5);
  }
  SUBCASE("thermal floor: each bounce the wall's draw for that hit") {
    const ThermalRule floor{.temperature = 1, .rng = {.seed = 5}};
    FallingEdEngine e(falling_settings(lx, ly, g, floor), one_disk(3, 10, 0.4, 1.5));
    const ExactBounces exact{3, 10, 0.4, 1.5, g.gx, g.gy, [&](std::uint64_t k, double u) {
                               return floor.outgoing_speed({.incoming = u, .id = 0, .counter = k});
                             }};
    check_lone_disk(e, exact, lx, 80, 8);
  }
}

TEST_CASE("a disk at rest on the floor: contacts no shorter than the TC time, no event storm; without TC a stall") {
  const UniformGravity g{0, -1};
  EdSettings s = falling_settings(10, 20, g);
  FallingEdEngine resting(s, one_disk(4, 0.5, 0.3, 0));
  resting.advance_to(0.1);
  const Ledger& l = resting.ledger();
  std::printf("disk at rest on the floor to t = 0.1: %llu floor hits (TC time %g)\n",
              (unsigned long long)l.bottom_wall_hits, s.tc_time);
  // Every hop lasts tc_time: 2 v / g with v = g tc / 2.
  CHECK(std::abs(static_cast<double>(l.bottom_wall_hits) - 0.1 / s.tc_time) <= 2);
  CHECK(std::abs(resting.particles().y[0] - 0.5) < 1e-12);
  CHECK(resting.particles().x[0] == doctest::Approx(4 + 0.3 * 0.1).epsilon(1e-10));
  // The energy the floor gave for the hops is booked.
  CHECK(std::abs(kinetic_energy(resting.particles()) -
                 (0.5 * 0.09 + l.bottom_wall_injected + l.body_force_work)) < 1e-12);
  s.tc_time = 0;
  s.stall_events = 1000;
  FallingEdEngine stuck(s, one_disk(4, 0.5, 0.3, 0));
  CHECK_THROWS_AS(stuck.advance_to(0.1), std::runtime_error);
}

TEST_CASE("an inelastic gas under tilted gravity: no overlap, energy books closed with the work of gravity, a "
          "saved state continues bit for bit") {
  EdSettings s = falling_settings(30, 40, {0.03, -0.2}, ThermalRule{.temperature = 1, .rng = {.seed = 3}});
  s.restitution = 0.9;
  s.check_overlaps = true;
  const Particles initial = initial_state({400, 1.0, 9}, s.box);
  FallingEdEngine run(s, initial);
  run.advance_to(30);
  const EdState saved = run.state();
  FallingEdEngine resumed(s, saved);
  run.advance_to(80);
  resumed.advance_to(80);
  const Ledger& l = run.ledger();
  std::printf("tilted inelastic gas to t = 80: %llu collisions, %llu floor hits, work of gravity %.4f\n",
              (unsigned long long)l.pairs.contacts_begun, (unsigned long long)l.bottom_wall_hits, l.body_force_work);
  CHECK(l.pairs.contacts_begun > 20000);
  const double k = kinetic_energy(run.particles());
  const double books = kinetic_energy(initial) + l.bottom_wall_injected + l.top_wall_injected -
                       l.pairs.dissipated_energy + l.body_force_work;
  CHECK(std::abs(k - books) < 1e-9 * k);
  CHECK(bitwise_equal(run.particles().x, resumed.particles().x));
  CHECK(bitwise_equal(run.particles().y, resumed.particles().y));
  CHECK(bitwise_equal(run.particles().vx, resumed.particles().vx));
  CHECK(bitwise_equal(run.particles().vy, resumed.particles().vy));
  CHECK(run.ledger().body_force_work == resumed.ledger().body_force_work);
  // Gravity along x accelerates every disk alike: P_x grows as N g_x t (the walls keep v_x).
  double px0 = 0, px = 0;
  for (const double v : initial.vx) px0 += v;
  for (const double v : run.particles().vx) px += v;
  CHECK(px - px0 == doctest::Approx(400 * 0.03 * 80).epsilon(1e-9));
}

TEST_CASE("the flat engine refuses a gravity it would leave out; the falling one a gravity that is not finite") {
  EdSettings s = falling_settings(10, 20, {0, -1});
  CHECK_THROWS_WITH_AS(EdEngine(s, one_disk(4, 5, 0, 0)), doctest::Contains("needs the falling engine"),
                       std::invalid_argument);
  s.gravity.gy = std::nan("");
  CHECK_THROWS_WITH_AS(FallingEdEngine(s, one_disk(4, 5, 0, 0)), doctest::Contains("must be finite"),
                       std::invalid_argument);
}

// With x periodic and walls that keep v_x, a gravity along x is a Galilean boost: in the
// frame falling with it, x' = x - g_x t^2 / 2, the run is the flat table's, disk for disk
// (the DEM's version is in gravity_test). Not bit for bit: the cell exits along x come at
// other times, and the chaos of the gas grows their round-off.
TEST_CASE("along the periodic x, gravity is a boost: in the falling frame the thermal box is the flat one") {
  EdSettings flat_settings = falling_settings(100, 20, {0, 0}, ThermalRule{.temperature = 1, .rng = {.seed = 4}});
  flat_settings.restitution = 0.9;
  EdSettings falling = flat_settings;
  falling.gravity = {0.05, 0};
  const Particles initial = initial_state({1000, 1.0, 5}, flat_settings.box);
  EdEngine flat(flat_settings, initial);
  FallingEdEngine tilted(falling, initial);
  flat.advance_to(1);
  tilted.advance_to(1);
  REQUIRE(tilted.ledger().bottom_wall_hits > 30);
  CHECK(tilted.ledger().bottom_wall_hits == flat.ledger().bottom_wall_hits);
  CHECK(tilted.ledger().pairs.contacts_begun == flat.ledger().pairs.contacts_begun);
  const double t = 1, gx = 0.05;
  const Particles &a = flat.particles(), &b = tilted.particles();
  double worst = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    const double dx = Box::minimum_image(b.x[i] - 0.5 * gx * t * t - a.x[i], 100);
    worst = std::max({worst, std::abs(dx), std::abs(b.y[i] - a.y[i]), std::abs(b.vx[i] - gx * t - a.vx[i]),
                      std::abs(b.vy[i] - a.vy[i])});
  }
  std::printf("event-driven, falling frame against the flat box at t = %g: largest difference %.2e\n", t, worst);
  CHECK(worst < 1e-6);
}

// An elastic gas above a thermal wall at T is in equilibrium at T: under gravity its
// density falls off as exp(-m g y / T), to the hard disks' own pressure (Henderson) at
// the floor. The mean height of the disks is checked against the local equilibrium
// profile within 3 standard errors of 20 block means (blocks of 5000 time units for the
// event-driven engine, 500 for the DEM; a fall across the scale height takes ~30). Over
// 4 seeds to t = 2e5 the event-driven engine gives 16.796 +- 0.01 against 16.80 for the
// hard disks and 16.74 for the ideal gas.
TEST_CASE("barometric profile above a thermal wall: the event-driven engine and the DEM") {
  const Column c;
  const double expected = hard_disk_mean_height(c.n, c.lx, c.ly, c.g, 1);
  const double ideal_scale = 1 / c.g, span = c.ly - 1;
  const double ideal = ideal_scale - span / std::expm1(span / ideal_scale);
  std::printf("barometric column: mean height %.4f expected (hard disks), %.4f for an ideal gas\n", expected, ideal);
  auto judge = [&](const char* engine, const testing::MeanErr& m) {
    std::printf("%s: mean height %.4f +- %.4f, %.1f errors from the expected\n", engine, m.mean, m.err,
                (m.mean - expected) / m.err);
    CHECK(m.err < 0.01 * expected);
    CHECK(std::abs(m.mean - expected) < 3 * m.err);
  };
  SUBCASE("event-driven") {
    EdSettings s = falling_settings(c.lx, c.ly, {0, -c.g}, ThermalRule{.temperature = 1, .rng = {.seed = 21}});
    FallingEdEngine e(s, initial_state({c.n, 1.0, 22}, s.box));
    judge("event-driven", block_mean_height(c, 100500, [&](double t) {
            e.advance_to(t);
            return mean_height(e.particles());
          }));
  }
  SUBCASE("DEM") {
    using FallingThermalBox = DemEngine<LinearSpringDashpot, Wall<ThermalRule>, Wall<SpecularRule>, UniformGravity,
                                        testing::all_tallies>;
    testing::SmallScene scene;
    scene.n = c.n, scene.lx = c.lx, scene.ly = c.ly, scene.restitution = 1;
    scene.contact_time = 0.08, scene.steps_per_contact = 5;
    tbb::global_control one(tbb::global_control::max_allowed_parallelism, 1);
    FallingThermalBox e(scene.settings(), scene.law(), scene.initial(), testing::thermal_bottom(1, 23),
                        testing::elastic_top(c.ly), UniformGravity{0, -c.g});
    judge("DEM", block_mean_height(c, 10500, [&](double t) {
            e.run(static_cast<std::uint64_t>(std::llround((t - e.time()) / scene.settings().dt)));
            return mean_height(e.particles());
          }));
  }
}
