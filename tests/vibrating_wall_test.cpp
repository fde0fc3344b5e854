// The vibrating wall in the small-amplitude limit (walls/wall_rules.hpp): the rule against
// numbers worked by hand, then both engines against the exact bounce map of disks that
// only meet the walls, and a gas it drives in both engines.
#include <doctest/doctest.h>

#include <cmath>
#include <random>
#include <vector>

#include "shaker/ed/ed_engine.hpp"
#include "shaker/walls/horizontal_wall.hpp"
#include "shaker/walls/wall_rule_registry.hpp"
#include "support/small_scenes.hpp"
#include "support/statistics.hpp"

using namespace shaker;
using namespace shaker::testing;

namespace {

using VibratedBox = DemEngine<LinearSpringDashpot, Wall<VibratingRule>, Wall<SpecularRule>, NoBodyForce, all_tallies>;

TEST_CASE("a disk leaves the vibrating wall as from a moving mirror, and one the wall outruns as from the wall at rest") {
  const VibratingRule rule{.speed_amplitude = 0.5, .frequency = 2};
  // V(0) = 0.5: v_y' = 2 V - v_y = 1 + 0.7.
  CHECK(rule.outgoing_speed({.incoming = 0.7, .id = 0, .counter = 0, .time = 0}) == doctest::Approx(1.7));
  // w t = pi / 2: V = 0, a mirror at rest.
  CHECK(rule.outgoing_speed({.incoming = 0.7, .id = 0, .counter = 0, .time = M_PI / 4}) ==
        doctest::Approx(0.7).epsilon(1e-15));
  // w t = 2 pi / 3: V = -0.25, 0.7 - 0.5.
  CHECK(rule.outgoing_speed({.incoming = 0.7, .id = 0, .counter = 0, .time = M_PI / 3}) == doctest::Approx(0.2));
  // w t = pi: V = -0.5 recedes faster than half of 0.7: outrun, it leaves with 0.7.
  CHECK(rule.outgoing_speed({.incoming = 0.7, .id = 0, .counter = 0, .time = M_PI / 2}) == 0.7);
  // Neither the disk nor the counter matters: the wall is deterministic.
  CHECK(rule.outgoing_speed({.incoming = 0.7, .id = 9, .counter = 4, .time = 0}) == doctest::Approx(1.7));

  // Through the wall kernel: a disk past the plane at the end of a step is put where it
  // would be had it left at the moment of impact; v_x is kept.
  Particles p;
  p.resize(1);
  p.x[0] = 3;
  p.vx[0] = 0.4;
  p.vy[0] = -1;
  p.y[0] = 0.5 - 0.01;  // 0.01 past the contact plane: the impact was 0.01 ago
  const Wall<VibratingRule> wall{.plane = {.position = 0, .normal = 1}, .rule = rule};
  WallTally tally;
  const double now = 1.01;
  wall.apply(p, std::vector<std::uint32_t>{0}, 1, now, tally);
  const double out = 1 + 2 * 0.5 * std::cos(2 * 1.0);  // at the impact, t = 1
  CHECK(p.vy[0] == doctest::Approx(out).epsilon(1e-14));
  CHECK(p.y[0] == doctest::Approx(0.5 + out * 0.01).epsilon(1e-14));
  CHECK(p.vx[0] == 0.4);
  CHECK(tally.hits == 1);
  CHECK(tally.injected_energy == doctest::Approx(0.5 * (out * out - 1)).epsilon(1e-14));
}

TEST_CASE("a vibrating wall refuses a negative or non-finite amplitude or frequency, naming it") {
  CHECK_THROWS_WITH_AS(VibratingRule({.speed_amplitude = -1, .frequency = 1}).check(),
                       doctest::Contains("vibration speed -1"), std::invalid_argument);
  CHECK_THROWS_WITH_AS(VibratingRule({.speed_amplitude = 1, .frequency = NAN}).check(),
                       doctest::Contains("vibration frequency"), std::invalid_argument);
  CHECK_NOTHROW(make_wall_rule("vibrating", {.vibration_speed = 0, .vibration_frequency = 0}));
  CHECK_THROWS_WITH_AS(make_wall_rule("wobbly", {}), doctest::Contains("unknown wall rule 'wobbly'"),
                       std::invalid_argument);
}

// Disks in a column each (2 apart in x, equal v_x: they never meet) bounce between the
// vibrating bottom and the elastic top. Each one's motion is the bounce map: from the
// bottom contact plane at speed u it returns after 2 (ly - 1) / u and leaves again with
// the rule's speed at that time.
struct Column {
  double y0, u0;  // start height and downward speed
};

struct MapResult {
  double y = 0, vy = 0;
  std::uint64_t hits = 0, outrun = 0;
  double injected = 0;
};

MapResult bounce_map(const Column& c, double ly, const VibratingRule& rule, double t_end) {
  MapResult r;
  double t = (c.y0 - 0.5) / c.u0, u = c.u0;  // first impact
  if (t > t_end) return {c.y0 - c.u0 * t_end, -c.u0, 0, 0, 0};
  for (;;) {
    const double out = rule.outgoing_speed({.incoming = u, .id = 0, .counter = 0, .time = t});
    if (u + 2 * rule.wall_velocity(t) <= 0) ++r.outrun;
    ++r.hits;
    r.injected += 0.5 * (out * out - u * u);
    u = out;
    const double next = t + 2 * (ly - 1) / u;
    if (next > t_end) break;
    t = next;
  }
  const double s = u * (t_end - t);  // travelled since the last impact
  if (s <= ly - 1) {
    r.y = 0.5 + s, r.vy = u;
  } else {
    r.y = (ly - 0.5) - (s - (ly - 1)), r.vy = -u;
  }
  return r;
}

TEST_CASE("both engines follow the exact bounce map of the vibrating wall, and the outrun disks leave at rest-wall speed") {
  const double ly = 4, t_end = 6, vx = 0.3;
  const VibratingRule rule{.speed_amplitude = 0.5, .frequency = 2};
  std::mt19937_64 gen(17);
  std::uniform_real_distribution<double> speed(0.2, 1.5), height(0.6, ly - 0.6);
  std::vector<Column> columns(16);
  for (auto& c : columns) c = {height(gen), speed(gen)};
  Particles p;
  p.resize(columns.size());
  for (std::uint32_t k = 0; k < columns.size(); ++k) {
    p.x[k] = 1 + 2.0 * k;
    p.y[k] = columns[k].y0;
    p.vx[k] = vx;
    p.vy[k] = -columns[k].u0;
    p.id[k] = k;
  }
  const Box box{2.0 * columns.size(), ly, false};

  std::vector<MapResult> expected;
  std::uint64_t hits = 0, outrun = 0;
  double injected = 0;
  for (const Column& c : columns) {
    expected.push_back(bounce_map(c, ly, rule, t_end));
    hits += expected.back().hits;
    outrun += expected.back().outrun;
    injected += expected.back().injected;
  }
  REQUIRE(outrun > 0);  // the map passes through the outrun branch
  REQUIRE(hits > outrun);

  // Each engine's disks against the map, by id; `tolerance` covers the DEM's round-off of
  // x += dt v, amplified by at most a few bounces.
  auto check = [&](const auto& engine, double tolerance) {
    const Particles& q = engine.particles();
    std::vector<double> vx_now, vy_now;
    engine.synchronized_velocities(vx_now, vy_now);
    for (std::size_t i = 0; i < q.size(); ++i) {
      const MapResult& m = expected[q.id[i]];
      INFO("disk " << q.id[i]);
      CHECK(q.y[i] == doctest::Approx(m.y).epsilon(tolerance));
      CHECK(vy_now[i] == doctest::Approx(m.vy).epsilon(tolerance));
      CHECK(vx_now[i] == vx);
    }
    CHECK(engine.ledger().bottom_wall_hits == hits);
    CHECK(engine.ledger().bottom_wall_injected == doctest::Approx(injected).epsilon(tolerance));
    CHECK(engine.ledger().pairs.contacts_begun == 0);
  };

  SUBCASE("event-driven") {
    EdSettings s{.box = box, .restitution = 1, .bottom_rule = rule};
    s.check_overlaps = true;
    EdEngine e(s, p);
    e.advance_to(t_end);
    check(e, 1e-12);
  }
  SUBCASE("DEM") {
    const SmallScene scene{.lx = box.lx, .ly = ly, .restitution = 1, .contact_time = 0.02, .steps_per_contact = 20};
    VibratedBox e(scene.settings(), scene.law(), p, {.plane = WallPlane::bottom_of(box), .rule = rule},
                  elastic_top(ly));
    e.advance_to(t_end);
    REQUIRE(e.time() == doctest::Approx(t_end));
    check(e, 1e-9);
  }
}

// A dissipative gas on the vibrating wall, in both engines: the energy ledger closes (the
// wall's work minus the collisions' losses is the change of the gas's energy), and the
// steady temperatures agree within their statistical errors. The temperature wanders
// slowly (docs/physics.md), so its error comes from independent seeds, not from blocks of
// one run.
TEST_CASE("a vibrated dissipative gas: the energy ledger closes and both engines agree on its temperature") {
  const VibratingRule rule{.speed_amplitude = 1, .frequency = 7};
  const double t_relax = 200, t_measure = 1500;
  const int seeds = 4;

  struct Result {
    double temperature = 0;  // time average of (1/N) sum |v|^2 / 2, sampled every time unit
    double energy_change = 0, injected = 0, dissipated = 0;
  };
  auto measure = [&](auto& engine, auto&& energy, std::size_t n) {
    engine.advance_to(t_relax);
    const Ledger start = engine.ledger();
    const double e0 = energy(engine);
    Result r;
    for (int k = 1; k <= t_measure; ++k) {
      engine.advance_to(t_relax + k);
      r.temperature += kinetic_energy(engine) / n / t_measure;
    }
    const Ledger& end = engine.ledger();
    r.energy_change = energy(engine) - e0;
    r.injected = end.bottom_wall_injected - start.bottom_wall_injected;
    r.dissipated = end.pairs.dissipated_energy - start.pairs.dissipated_energy;
    return r;
  };
  std::vector<double> hard_t, soft_t;
  for (int seed = 1; seed <= seeds; ++seed) {
    const SmallScene scene{.n = 100, .lx = 20, .ly = 40, .restitution = 0.96, .contact_time = 0.01,
                           .steps_per_contact = 20, .seed = std::uint64_t(seed)};
    EdEngine ed(EdSettings{.box = {scene.lx, scene.ly, false}, .restitution = scene.restitution, .bottom_rule = rule},
                scene.initial());
    const Result hard = measure(ed, [](const auto& e) { return kinetic_energy(e); }, scene.n);
    VibratedBox dem(scene.settings(), scene.law(), scene.initial(), {.plane = {0, 1}, .rule = rule},
                    elastic_top(scene.ly));
    const Result soft =
        measure(dem, [](const auto& e) { return kinetic_energy(e) + e.potential_energy(); }, scene.n);
    INFO("seed " << seed);
    MESSAGE("seed " << seed << ": T = " << hard.temperature << " (ED), " << soft.temperature << " (DEM); wall work "
                    << hard.injected << ", " << soft.injected);
    // The ledger: exact for hard disks; for the DEM to the scheme's O(dt^2), below 1% of
    // the energy that flowed through at t_c / dt = 20 (conservation_test).
    CHECK(std::abs(hard.injected - hard.dissipated - hard.energy_change) < 1e-9 * hard.injected);
    CHECK(std::abs(soft.injected - soft.dissipated - soft.energy_change) < 1e-2 * soft.injected);
    // The wall drives the gas: far more work flows in than the gas holds.
    CHECK(hard.injected > 10 * hard.temperature * scene.n);
    hard_t.push_back(hard.temperature);
    soft_t.push_back(soft.temperature);
  }
  const auto [t_hard, err_hard] = mean_err(hard_t);
  const auto [t_soft, err_soft] = mean_err(soft_t);
  MESSAGE("T = " << t_hard << " +- " << err_hard << " (ED), " << t_soft << " +- " << err_soft << " (DEM)");
  // Within 3 combined standard errors (t_c = 0.01 biases the DEM's temperature by about
  // 0.2%, far below them).
  CHECK(std::abs(t_soft - t_hard) < 3 * std::hypot(err_hard, err_soft));
}

}  // namespace
