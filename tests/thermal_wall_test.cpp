// Walls (walls/horizontal_wall.hpp, walls/wall_rules.hpp): the thermal wall's outgoing
// speed distribution, the kinematics of the impact, determinism of the draws, the elastic
// wall, and an engine that keeps its disks inside the box.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <numeric>
#include <random>
#include <vector>

#include "support/small_scenes.hpp"
#include "support/statistics.hpp"

using namespace shaker;
using namespace shaker::testing;

namespace {

// Disks just past the bottom contact plane (wall at y = 0, normal +1) as a drift of at
// most one step dt would leave them: y = 0.5 - |vy| * dt * u.
struct Impacts {
  Particles p;
  std::vector<double> y_in, vy_in;
  std::vector<std::uint32_t> all;
};

Impacts impacts(std::size_t m, std::uint64_t seed, double dt = 1e-3) {
  std::mt19937_64 gen(seed);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  Impacts s;
  s.p.resize(m);
  for (std::size_t i = 0; i < m; ++i) {
    s.p.vx[i] = 4 * u01(gen) - 2;
    s.p.vy[i] = -(0.01 + 3 * u01(gen));
    s.p.y[i] = 0.5 - (-s.p.vy[i]) * dt * (1e-6 + u01(gen));
    s.p.x[i] = 10 * u01(gen);
  }
  s.y_in = s.p.y;
  s.vy_in = s.p.vy;
  s.all.resize(m);
  std::iota(s.all.begin(), s.all.end(), 0u);
  return s;
}

}  // namespace

TEST_CASE("thermal wall: one impact per disk, outgoing speeds Rayleigh at the wall temperature") {
  constexpr std::size_t m = 20000;
  for (const double temperature : {1.0, 2.5}) {
    // A different wall seed per temperature: with the same uniforms the speeds would only
    // be rescaled by sqrt(T) and both KS statistics would be the same number.
    const std::uint64_t input_seed = 12345, wall_seed = temperature == 1.0 ? 99 : 100;
    const std::uint64_t step = 17;
    INFO("T " << temperature << " input seed " << input_seed << " wall seed " << wall_seed << " step " << step);
    Impacts s = impacts(m, input_seed);
    const Particles before = s.p;
    const Wall<ThermalRule> wall{.plane = {0.0, 1.0}, .rule = {temperature, {wall_seed}}};
    WallTally tally;
    wall.apply(s.p, s.all, step, 0.0, tally);

    CHECK(tally.hits == m);
    std::vector<double> out(m);
    double injected = 0, worst_position = 0;
    std::size_t vx_changed = 0, not_leaving = 0, x_changed = 0;
    for (std::size_t i = 0; i < m; ++i) {
      out[i] = s.p.vy[i];
      if (std::memcmp(&s.p.vx[i], &before.vx[i], sizeof(double)) != 0) ++vx_changed;
      if (std::memcmp(&s.p.x[i], &before.x[i], sizeof(double)) != 0) ++x_changed;
      if (!(s.p.vy[i] > 0)) ++not_leaving;
      // Left the wall at the moment of impact with the drawn speed.
      const double since_impact = (0.5 - s.y_in[i]) / -s.vy_in[i];
      worst_position = std::max(worst_position, std::abs(s.p.y[i] - (0.5 + s.p.vy[i] * since_impact)));
      injected += 0.5 * (s.p.vy[i] * s.p.vy[i] - s.vy_in[i] * s.vy_in[i]);
    }
    CHECK(vx_changed == 0);
    CHECK(x_changed == 0);
    CHECK(not_leaving == 0);
    INFO("worst position error " << worst_position);
    CHECK(worst_position < 1e-12);
    INFO("tally " << tally.injected_energy << " recomputed " << injected);
    CHECK(std::abs(tally.injected_energy - injected) <= 1e-9 * std::abs(injected));

    const double d = ks_distance(out, RayleighCdf{temperature}), crit = ks_critical_1pct(m);
    std::printf("thermal wall T = %.2f, M = %zu: KS D = %.5f (1%% critical %.5f)\n", temperature, m, d, crit);
    INFO("KS D " << d << " critical " << crit);
    CHECK(d < crit);
  }
}

TEST_CASE("thermal wall: the KS check rejects a wrong temperature") {
  // Without power the Rayleigh check above would prove nothing; a 10 % error in T is
  // already several critical values away at M = 20000.
  constexpr std::size_t m = 20000;
  const std::uint64_t input_seed = 4242, wall_seed = 5;
  INFO("input seed " << input_seed << " wall seed " << wall_seed);
  Impacts s = impacts(m, input_seed);
  const Wall<ThermalRule> wall{.plane = {0.0, 1.0}, .rule = {1.0, {wall_seed}}};
  WallTally tally;
  wall.apply(s.p, s.all, 3, 0.0, tally);
  const double crit = ks_critical_1pct(m);
  CHECK(ks_distance(s.p.vy, RayleighCdf{1.0}) < crit);
  for (const double wrong : {1.1, 1.3, 0.8}) {
    const double d = ks_distance(s.p.vy, RayleighCdf{wrong});
    std::printf("drawn at T = 1, tested against T = %.2f: KS D = %.5f (1%% critical %.5f)\n", wrong, d, crit);
    INFO("against T " << wrong << " D " << d);
    CHECK(d > crit);
  }
}

TEST_CASE("thermal wall: a draw is a pure function of (seed, id, step)") {
  const ThermalRule a{1.0, {2024}}, b{1.0, {2024}}, other_seed{1.0, {2025}};
  INFO("seed 2024");
  for (std::uint32_t id : {0u, 1u, 777u, 4000000000u})
    for (std::uint64_t step : {0ull, 1ull, 123456789ull}) {
      INFO("id " << id << " step " << step);
      const double v = a.outgoing_speed({.incoming = 1.0, .id = id, .counter = step});
      CHECK(v > 0);
      CHECK(v == a.outgoing_speed({.incoming = 1.0, .id = id, .counter = step}));
      CHECK(v == b.outgoing_speed({.incoming = 1.0, .id = id, .counter = step}));
      // The incoming speed does not enter the thermal law.
      CHECK(v == a.outgoing_speed({.incoming = 3.7, .id = id, .counter = step}));
      CHECK(v != a.outgoing_speed({.incoming = 1.0, .id = id, .counter = step + 1}));
      CHECK(v != a.outgoing_speed({.incoming = 1.0, .id = id + 1, .counter = step}));
      CHECK(v != other_seed.outgoing_speed({.incoming = 1.0, .id = id, .counter = step}));
    }
}

TEST_CASE("thermal wall: applying to the same disks twice gives bitwise the same result") {
  const std::uint64_t input_seed = 31;
  INFO("input seed " << input_seed);
  Impacts s1 = impacts(1000, input_seed), s2 = impacts(1000, input_seed);
  // Candidates in another order: the result must not depend on the visiting order.
  std::reverse(s2.all.begin(), s2.all.end());
  const Wall<ThermalRule> wall{.plane = {0.0, 1.0}, .rule = {1.5, {8}}};
  WallTally t1, t2;
  wall.apply(s1.p, s1.all, 10, 0.0, t1);
  wall.apply(s2.p, s2.all, 10, 0.0, t2);
  CHECK(t1.hits == t2.hits);
  CHECK(s1.p.y == s2.p.y);
  CHECK(s1.p.vy == s2.p.vy);
}

TEST_CASE("thermal wall: disks short of the plane and disks not in the candidate list are untouched") {
  Particles p;
  p.resize(3);
  p.y = {0.5 + 1e-9, 0.4, 0.4};
  p.vy = {-1, -1, -1};
  const Particles before = p;
  const Wall<ThermalRule> wall{.plane = {0.0, 1.0}, .rule = {1.0, {1}}};
  WallTally tally;
  wall.apply(p, std::vector<std::uint32_t>{0, 1}, 0, 0.0, tally);  // disk 2 is past the plane but not a candidate
  CHECK(tally.hits == 1);
  CHECK(p.y[0] == before.y[0]);
  CHECK(p.vy[0] == before.vy[0]);
  CHECK(p.vy[1] > 0);
  CHECK(p.y[2] == before.y[2]);
  CHECK(p.vy[2] == before.vy[2]);
}

TEST_CASE("specular wall mirrors position and normal velocity and injects no energy") {
  const Wall<SpecularRule> bottom{.plane = {0.0, 1.0}, .rule = {}};
  const std::uint64_t input_seed = 77;
  INFO("input seed " << input_seed);
  Impacts s = impacts(5000, input_seed);
  const Particles before = s.p;
  WallTally tally;
  bottom.apply(s.p, s.all, 0, 0.0, tally);
  CHECK(tally.hits == 5000);
  CHECK(tally.injected_energy == 0);
  double worst = 0;
  std::size_t vy_not_negated = 0;
  for (std::size_t i = 0; i < s.p.size(); ++i) {
    worst = std::max(worst, std::abs(s.p.y[i] - (1 - before.y[i])));
    if (s.p.vy[i] != -before.vy[i]) ++vy_not_negated;
  }
  CHECK(s.p.vx == before.vx);
  CHECK(vy_not_negated == 0);
  // y' = 0.5 + v (0.5 - y) / v: mirrored up to the rounding of the divide and multiply.
  INFO("worst |y' - (1 - y)| " << worst);
  CHECK(worst < 1e-15);
}

TEST_CASE("specular top wall mirrors about ly - 0.5") {
  const double ly = 37.5;
  const Wall<SpecularRule> top{.plane = {ly, -1.0}, .rule = {}};
  Particles p;
  p.resize(4);
  p.y = {ly - 0.5 + 1e-3, ly - 0.5 + 0.02, ly - 0.5 - 0.1, ly - 0.5 + 0.01};
  p.vy = {2.0, 0.5, 1.0, -0.3};  // the last is already leaving: only the overlap is undone
  p.vx = {0.1, -0.2, 0.3, 0.4};
  const Particles before = p;
  WallTally tally;
  top.apply(p, std::vector<std::uint32_t>{0, 1, 2, 3}, 5, 0.0, tally);
  CHECK(tally.hits == 2);
  CHECK(tally.injected_energy == 0);
  for (int i : {0, 1, 3}) {
    INFO("disk " << i << " y " << p.y[i]);
    CHECK(p.y[i] == doctest::Approx(2 * (ly - 0.5) - before.y[i]).epsilon(1e-14));
    CHECK(p.y[i] < ly - 0.5);
  }
  CHECK(p.vy[0] == -2.0);
  CHECK(p.vy[1] == -0.5);
  CHECK(p.vy[3] == -0.3);
  CHECK(p.y[2] == before.y[2]);  // short of the plane
  CHECK(p.vy[2] == 1.0);
  CHECK(p.vx == before.vx);
}

TEST_CASE("engine with a thermal floor keeps P_x and every disk inside the walls") {
  SmallScene scene;
  INFO("scene seed " << scene.seed << " n " << scene.n << " box " << scene.lx << " x " << scene.ly);
  auto box = scene.thermal_box();
  const double p0 = momentum_x(box);
  const double lo = 0.5 - 1e-9, hi = scene.ly - 0.5 + 1e-9;
  std::size_t escapes = 0;
  std::uint64_t first_escape_step = 0;
  double worst_p = 0;
  for (int k = 0; k < 20000; ++k) {
    box.step();
    for (double y : box.particles().y)
      if (!(y >= lo && y <= hi)) {
        if (escapes++ == 0) first_escape_step = box.steps();
      }
    if (k % 500 == 499) worst_p = std::max(worst_p, std::abs(momentum_x(box) - p0));
  }
  worst_p = std::max(worst_p, std::abs(momentum_x(box) - p0));
  std::printf("thermal box, %llu steps: %llu bottom hits, %llu top hits, injected %.4f, max |dP_x| %.3e\n",
              (unsigned long long)box.steps(), (unsigned long long)box.ledger().bottom_wall_hits,
              (unsigned long long)box.ledger().top_wall_hits, box.ledger().bottom_wall_injected, worst_p);
  INFO("escapes " << escapes << " first at step " << first_escape_step);
  CHECK(escapes == 0);
  CHECK(box.ledger().bottom_wall_hits > 0);
  CHECK(box.ledger().top_wall_hits > 0);
  CHECK(box.ledger().top_wall_injected == 0);
  CHECK(worst_p < 1e-9);
}
