// The event-driven hard-disk engine (engine/include/shaker/ed): free-flight algebra, the
// binary collision, energy conservation of elastic systems, no overlaps, the calendar
// against the reference schedule, a state saved with every pending prediction, the TC model against inelastic collapse, the thermal wall, bad input. P_x
// conservation, the energy ledger and determinism, which the DEM promises too, are in
// engine_properties_test. shaker-bench-ed measures its speed at the paper's geometry
// (docs/physics.md; Argentina, Clerc & Soto, PRL 89, 044301).
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <functional>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "shaker/ed/ed_engine.hpp"
#include "shaker/ed/event_schedule.hpp"
#include "shaker/ed/free_flight.hpp"
#include "shaker/init/initial_state.hpp"
#include "support/statistics.hpp"

using namespace shaker;
using shaker::testing::ks_critical_1pct;
using shaker::testing::ks_distance;
using shaker::testing::RayleighCdf;

namespace {

double kinetic_energy(const Particles& p) {
  double k = 0;
  for (std::size_t i = 0; i < p.size(); ++i) k += 0.5 * (p.vx[i] * p.vx[i] + p.vy[i] * p.vy[i]);
  return k;
}

double momentum_x(const Particles& p) {
  double s = 0;
  for (double v : p.vx) s += v;
  return s;
}

// A gas from initial_state: n disks at initial temperature 1 in a box.
struct EdScene {
  std::size_t n = 300;
  double lx = 20, ly = 50;
  bool periodic_y = false;
  double restitution = 1;
  bool thermal_bottom = true;
  std::uint64_t seed = 11;       // initial state
  std::uint64_t wall_seed = 11;  // thermal wall draws
  bool check_overlaps = false;

  Box box() const { return {lx, ly, periodic_y}; }
  EdSettings settings() const {
    EdSettings s;
    s.box = box();
    s.restitution = restitution;
    if (thermal_bottom)
      s.bottom_rule = ThermalRule{.temperature = 1, .rng = {.seed = wall_seed}};
    else
      s.bottom_rule = SpecularRule{};
    s.check_overlaps = check_overlaps;
    return s;
  }
  Particles initial() const { return initial_state({n, 1.0, seed}, box()); }
  EdEngine engine() const { return EdEngine(settings(), initial()); }
};

// Two disks in an otherwise empty periodic box.
Particles two_disks(double x0, double y0, double vx0, double vy0, double x1, double y1, double vx1, double vy1) {
  Particles p;
  p.resize(2);
  p.x = {x0, x1};
  p.y = {y0, y1};
  p.vx = {vx0, vx1};
  p.vy = {vy0, vy1};
  return p;
}

// Smallest distance between any two disks (O(N^2) oracle, minimum image).
double closest_pair(const Particles& p, const Box& box) {
  double best = 1e300;
  for (std::size_t i = 0; i < p.size(); ++i)
    for (std::size_t j = i + 1; j < p.size(); ++j) {
      const double dx = Box::minimum_image(p.x[i] - p.x[j], box.lx);
      double dy = p.y[i] - p.y[j];
      if (box.periodic_y) dy = Box::minimum_image(dy, box.ly);
      best = std::min(best, dx * dx + dy * dy);
    }
  return std::sqrt(best);
}

bool bitwise_equal(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
}

bool same_state(const Particles& a, const Particles& b) {
  return bitwise_equal(a.x, b.x) && bitwise_equal(a.y, b.y) && bitwise_equal(a.vx, b.vx) && bitwise_equal(a.vy, b.vy);
}

bool same_ledger(const Ledger& a, const Ledger& b) {
  return a.time == b.time && a.pairs.contacts_begun == b.pairs.contacts_begun &&
         a.pairs.dissipated_energy == b.pairs.dissipated_energy &&
         a.pairs.virial_xx_time_integral == b.pairs.virial_xx_time_integral &&
         a.pairs.virial_yy_time_integral == b.pairs.virial_yy_time_integral &&
         a.bottom_wall_hits == b.bottom_wall_hits && a.top_wall_hits == b.top_wall_hits &&
         a.bottom_wall_injected == b.bottom_wall_injected && a.top_wall_injected == b.top_wall_injected;
}

}  // namespace

// ---------------------------------------------------------------- free-flight algebra

TEST_CASE("free flight: contact, wall and cell-exit times") {
  using namespace shaker::ed;
  // Head-on at distance 3, closing at 2: contact after (3 - 1) / 2.
  CHECK(contact_time(-3, 0, 2, 0) == doctest::Approx(1.0).epsilon(1e-15));
  CHECK(contact_time(3, 0, 2, 0) == never);   // receding
  CHECK(contact_time(-3, 2, 1, 0) == never);  // passes at impact parameter 2 > 1
  // Oblique: impact parameter 0.6, contact when the x separation is 0.8.
  CHECK(contact_time(-3, 0.6, 1, 0) == doctest::Approx(2.2).epsilon(1e-14));
  // Touching by round-off and approaching: now.
  CHECK(contact_time(-(1 - 1e-15), 0, 1, 0) == 0);
  CHECK(wall_arrival_time(2.0, 4.0) == 0.5);
  CHECK(wall_arrival_time(-1e-16, 1.0) == 0);
  CHECK(wall_arrival_time(1.0, -1.0) == never);
  const CellExit e = cell_exit(0.5, 0.9, 1.0, 1.0, 0, 1, 0, 1, true);
  CHECK(e.axis == 1);
  CHECK(e.direction == 1);
  CHECK(e.time == doctest::Approx(0.1));
  CHECK(cell_exit(0.5, 0.9, 1.0, 1.0, 0, 1, 0, 1, false).axis == 0);  // y side is a wall
  CHECK(cell_exit(0.5, 0.5, 0, 0, 0, 1, 0, 1, true).time == never);
}

// ---------------------------------------------------------------- (4) binary collision

TEST_CASE("two disks head-on: outgoing / incoming normal speed is alpha") {
  for (const double alpha : {1.0, 0.96, 0.7, 0.3, 0.05}) {
    INFO("alpha " << alpha);
    EdSettings s;
    s.box = {10, 10, true};
    s.restitution = alpha;
    EdEngine e(s, two_disks(3, 5, 0.7, 0, 5, 5, -0.3, 0));
    e.advance_to(1.5);  // contact at t = 1
    const Particles& p = e.particles();
    CHECK(e.ledger().pairs.contacts_begun == 1);
    const double outgoing = p.vx[1] - p.vx[0];  // separating speed along n
    CHECK(std::abs(outgoing / 1.0 - alpha) < 1e-12);
    CHECK(std::abs(p.vx[0] + p.vx[1] - 0.4) < 1e-15);
    CHECK(p.vy[0] == 0);
    CHECK(p.vy[1] == 0);
    // Positions: they touched at x = 3.7 and 4.7 at t = 1 and flew for 0.5 since.
    CHECK(std::abs(p.x[0] - (3.7 + 0.5 * p.vx[0])) < 1e-14);
    CHECK(std::abs(p.x[1] - (4.7 + 0.5 * p.vx[1])) < 1e-14);
    const double lost = 0.5 * (0.49 + 0.09) - kinetic_energy(p);
    CHECK(std::abs(e.ledger().pairs.dissipated_energy - lost) < 1e-15);
    CHECK(std::abs(e.ledger().pairs.dissipated_energy - 0.25 * (1 - alpha * alpha)) < 1e-15);
    // Virial: x_ij dP_x,i = (-1) * (-(1 + alpha)/2) = (1 + alpha) / 2.
    CHECK(std::abs(e.ledger().pairs.virial_xx_time_integral - 0.5 * (1 + alpha)) < 1e-15);
    CHECK(e.ledger().pairs.virial_yy_time_integral == 0);
  }
}

TEST_CASE("an oblique collision keeps the tangential velocity and scales the normal one by alpha") {
  // Disk 0 from (3, 5) at (1, 0.2) onto disk 1 at rest at (5, 5.6).
  for (const double alpha : {1.0, 0.8, 0.4}) {
    INFO("alpha " << alpha);
    EdSettings s;
    s.box = {12, 12, true};
    s.restitution = alpha;
    const double vx0 = 1, vy0 = 0.2;
    EdEngine e(s, two_disks(3, 5, vx0, vy0, 5, 5.6, 0, 0));
    // Contact time from |(-2 + t, -0.6 + 0.2 t)| = 1.
    const double t_c = ed::contact_time(-2, -0.6, vx0, vy0);
    e.advance_to(t_c + 0.25);
    const Particles& p = e.particles();
    REQUIRE(e.ledger().pairs.contacts_begun == 1);
    const double rx = -2 + vx0 * t_c, ry = -0.6 + vy0 * t_c;  // r_0 - r_1 at contact
    const double r = std::hypot(rx, ry), nx = rx / r, ny = ry / r;
    const double vn_in = vx0 * nx + vy0 * ny, vt_in = -vx0 * ny + vy0 * nx;
    const double dvx = p.vx[0] - p.vx[1], dvy = p.vy[0] - p.vy[1];
    const double vn_out = dvx * nx + dvy * ny, vt_out = -dvx * ny + dvy * nx;
    INFO("vn in " << vn_in << " out " << vn_out << ", vt in " << vt_in << " out " << vt_out);
    CHECK(std::abs(vt_out - vt_in) < 1e-14);
    CHECK(std::abs(-vn_out / vn_in - alpha) < 1e-12);
    CHECK(std::abs(p.vx[0] + p.vx[1] - vx0) < 1e-15);
    CHECK(std::abs(p.vy[0] + p.vy[1] - vy0) < 1e-15);
  }
}

// ---------------------------------------------------------------- (1) energy, elastic

namespace {
// Largest relative energy change over `blocks` checkpoints up to t_end.
double worst_energy_change(EdEngine& e, double t_end, int blocks) {
  const double e0 = kinetic_energy(e.particles());
  double worst = 0;
  for (int b = 1; b <= blocks; ++b) {
    e.advance_to(t_end * b / blocks);
    worst = std::max(worst, std::abs(kinetic_energy(e.particles()) - e0) / e0);
  }
  return worst;
}
}  // namespace

TEST_CASE("elastic disks conserve energy to round-off: periodic box and elastic walls") {
  SUBCASE("periodic, area fraction 0.39") {
    EdScene scene;
    scene.n = 250;
    scene.lx = 20;
    scene.ly = 25;
    scene.periodic_y = true;
    INFO("seed " << scene.seed);
    EdEngine e = scene.engine();
    const double worst = worst_energy_change(e, 1000, 50);
    std::printf("ED periodic elastic, N = 250: %llu collisions, %llu events, max |dE/E| = %.2e\n",
                (unsigned long long)e.ledger().pairs.contacts_begun, (unsigned long long)e.events(), worst);
    CHECK(e.ledger().pairs.contacts_begun > 300000);
    CHECK(e.ledger().pairs.dissipated_energy == 0);
    CHECK(worst < 1e-10);
  }
  SUBCASE("elastic walls, area fraction 0.24") {
    EdScene scene;
    scene.n = 300;
    scene.lx = 20;
    scene.ly = 50;
    scene.thermal_bottom = false;
    INFO("seed " << scene.seed);
    EdEngine e = scene.engine();
    const double worst = worst_energy_change(e, 1500, 50);
    const Ledger& l = e.ledger();
    std::printf("ED elastic walls, N = 300: %llu collisions, %llu wall hits, max |dE/E| = %.2e\n",
                (unsigned long long)l.pairs.contacts_begun, (unsigned long long)(l.bottom_wall_hits + l.top_wall_hits),
                worst);
    CHECK(l.pairs.contacts_begun > 100000);
    CHECK(l.bottom_wall_hits > 1000);
    CHECK(l.top_wall_hits > 1000);
    CHECK(l.bottom_wall_injected == 0);
    CHECK(l.top_wall_injected == 0);
    CHECK(worst < 1e-10);
  }
}

// ---------------------------------------------------------------- (3) no overlaps

TEST_CASE("no overlap ever: the checking build, dense, dilute and a cluster under the lid") {
  struct Case {
    const char* what;
    EdScene scene;
    double t_end;
  };
  EdScene dense;  // area fraction 0.70, periodic, nearly elastic
  dense.n = 356;
  dense.lx = 20;
  dense.ly = 20;
  dense.periodic_y = true;
  dense.restitution = 0.98;
  dense.check_overlaps = true;
  EdScene dilute;  // area fraction 0.05 between a thermal floor and an elastic lid
  dilute.n = 100;
  dilute.lx = 40;
  dilute.ly = 40;
  dilute.restitution = 0.8;
  dilute.check_overlaps = true;
  EdScene cluster;  // a cold dense cluster forms under the lid: TC bursts, disks squeezed on the wall
  cluster.n = 200;
  cluster.lx = 20;
  cluster.ly = 30;
  cluster.restitution = 0.8;
  cluster.check_overlaps = true;
  for (const Case& c : {Case{"dense", dense, 100.0}, Case{"dilute", dilute, 2000.0}, Case{"cluster", cluster, 500.0}}) {
    INFO(c.what << ", seed " << c.scene.seed);
    EdEngine e = c.scene.engine();
    double closest = 1e300;
    for (int b = 1; b <= 20; ++b) {
      // Throws from inside on the first overlap beyond 1e-9.
      REQUIRE_NOTHROW(e.advance_to(c.t_end * b / 20));
      closest = std::min(closest, closest_pair(e.particles(), e.settings().box));
    }
    double lowest = 1e300, highest = -1e300;
    for (double y : e.particles().y) {
      lowest = std::min(lowest, y);
      highest = std::max(highest, y);
    }
    std::printf("ED overlap check, %s: %llu collisions, %llu made elastic, %llu events checked, "
                "closest pair at samples %.12f\n",
                c.what, (unsigned long long)e.ledger().pairs.contacts_begun,
                (unsigned long long)e.collisions_made_elastic(), (unsigned long long)e.events(), closest);
    CHECK(e.ledger().pairs.contacts_begun > 1000);
    CHECK(closest > 1 - 1e-9);
    if (!c.scene.periodic_y) {
      CHECK(lowest >= 0.5 - 1e-9);
      CHECK(highest <= c.scene.ly - 0.5 + 1e-9);
    }
  }
}

// ---------------------------------------------------------------- (5) determinism: the event schedule

TEST_CASE("the calendar keeps the least entry of the reference schedule through random updates") {
  const std::uint32_t n = 300;
  std::uniform_int_distribution<std::uint32_t> disk(0, n - 1);
  // Each case runs the clock forward as the engine does: the least entry is renewed to a
  // later time, and a few others change.
  struct Case {
    const char* what;
    std::function<double(std::mt19937_64&, double)> next;  // an entry's new time from now
  };
  const std::vector<Case> cases = {
      {"spread times", [](std::mt19937_64& g, double now) { return now + std::exponential_distribution<>(1.0)(g); }},
      // Many entries at one time (ties broken by the disk), crowding a window; some never.
      {"ties and never",
       [](std::mt19937_64& g, double now) {
         const int t = std::uniform_int_distribution<int>(0, 20)(g);
         return t == 20 ? ed::never : std::floor(now) + 0.5 * t;
       }},
      // Disks all but at rest: events so far off that their windows would overflow.
      {"far off",
       [](std::mt19937_64& g, double now) {
         return now + (std::uniform_int_distribution<int>(0, 9)(g) == 0 ? 1e30 : 1.0) *
                          std::exponential_distribution<>(1.0)(g);
       }},
      // A rate that changes a thousandfold every few time units: the buckets' width is
      // measured again and the entries filed anew.
      {"changing rate",
       [](std::mt19937_64& g, double now) {
         return now + (static_cast<int>(now / 3) % 2 == 0 ? 1.0 : 1e-3) * std::exponential_distribution<>(1.0)(g);
       }},
      // Gaps far longer than the calendar after a stretch of rapid events.
      {"bursts and gaps",
       [](std::mt19937_64& g, double now) {
         return now + (std::uniform_int_distribution<int>(0, 9)(g) == 0 ? 1e4 : 1e-6) *
                          std::exponential_distribution<>(1.0)(g);
       }},
  };
  for (const Case& c : cases) {
    INFO(c.what);
    std::mt19937_64 rng(5);
    ed::CalendarEventSchedule calendar;
    ed::ReferenceEventSchedule reference;
    calendar.reset(n);
    reference.reset(n);
    std::uint32_t stamp = 0;
    auto set = [&](std::uint32_t i, double t) {
      const ed::Event e{t, i, ed::cell_exit_x, ++stamp, 0};
      calendar.set(e);
      reference.set(e);
    };
    for (std::uint32_t i = 0; i < n; ++i) set(i, c.next(rng, 0));
    int mismatches = 0;
    for (int k = 0; k < 20000; ++k) {
      const ed::Event a = calendar.top(), b = reference.top();
      if (a.time != b.time || a.i != b.i || a.stamp_i != b.stamp_i) ++mismatches;
      if (!(b.time < ed::never)) break;
      set(b.i, c.next(rng, b.time));
      if (k % 7 == 0) set(disk(rng), c.next(rng, b.time));
    }
    CHECK(mismatches == 0);
    for (std::uint32_t i = 0; i < n; ++i) CHECK(calendar.of(i).stamp_i == reference.of(i).stamp_i);
  }
}

TEST_CASE("a saved state continues the same trajectory; one of an older build, the same physics") {
  EdScene scene;
  scene.restitution = 0.9;
  EdEngine run = scene.engine();
  run.advance_to(40);
  const EdState saved = run.state();
  // Each disk's next event is its earliest entry predicted from its current flight
  // (EdState): entries of an earlier flight (its counter behind) and later ones of the
  // current flight, as an older build saved them, must not change the run.
  EdState padded = saved;
  std::size_t outdated = 0;
  for (const ed::Event& e : saved.queue) {
    if (saved.stamp[e.i] > 0) {
      ed::Event old = e;
      old.time = saved.ledger.time;  // due at once, were it current
      --old.stamp_i;
      padded.queue.push_back(old);
      ++outdated;
    }
    if (std::isfinite(e.time) && e.time < saved.exit_time[e.i]) {
      ed::Event later = e;
      later.time = saved.exit_time[e.i];
      padded.queue.push_back(later);
    }
  }
  REQUIRE(outdated > scene.n / 2);
  std::reverse(padded.queue.begin(), padded.queue.end());
  // An older build kept no earliest contact apart: every contact is predicted again.
  EdState older = padded;
  older.pair_time.clear();
  older.pair_partner.clear();
  older.pair_stamp.clear();
  EdSettings checking = scene.settings();
  checking.check_overlaps = true;
  EdEngine resumed(scene.settings(), saved), resumed_padded(scene.settings(), padded), resumed_older(checking, older);
  run.advance_to(120);
  resumed.advance_to(120);
  resumed_padded.advance_to(120);
  REQUIRE_NOTHROW(resumed_older.advance_to(120));
  CHECK(run.ledger().pairs.contacts_begun > 5000);
  CHECK(same_state(run.particles(), resumed.particles()));
  CHECK(same_state(run.particles(), resumed_padded.particles()));
  CHECK(same_ledger(run.ledger(), resumed_padded.ledger()));
  // The older state's run: no overlap (checked at every event), and its energy books close.
  const Ledger& l = resumed_older.ledger();
  const double books = kinetic_energy(scene.initial()) + l.bottom_wall_injected +
                       l.top_wall_injected - l.pairs.dissipated_energy;
  CHECK(std::abs(kinetic_energy(resumed_older.particles()) - books) < 1e-9 * books);
  CHECK(l.pairs.contacts_begun > run.ledger().pairs.contacts_begun * 9 / 10);
}

TEST_CASE("the calendar and the indexed heap give bitwise the trajectory of the linear-scan reference schedule") {
  for (const bool periodic : {false, true}) {
    EdScene scene;
    scene.n = 120;
    scene.lx = 15;
    scene.ly = 20;
    scene.periodic_y = periodic;
    scene.restitution = 0.85;
    INFO(std::string(periodic ? "periodic" : "walls") << ", seed " << scene.seed);
    EdEngine fast(scene.settings(), scene.initial());
    ReferenceEdEngine oracle(scene.settings(), scene.initial());
    HeapEdEngine heap(scene.settings(), scene.initial());
    fast.advance_to(150);
    oracle.advance_to(150);
    heap.advance_to(150);
    std::printf("ED calendar vs reference schedule (%s): %llu collisions, %llu events\n", periodic ? "periodic" : "walls",
                (unsigned long long)fast.ledger().pairs.contacts_begun, (unsigned long long)fast.events());
    CHECK(fast.ledger().pairs.contacts_begun > 2000);
    CHECK(fast.events() == oracle.events());
    CHECK(same_state(fast.particles(), oracle.particles()));
    CHECK(same_ledger(fast.ledger(), oracle.ledger()));
    CHECK(heap.events() == oracle.events());
    CHECK(same_state(heap.particles(), oracle.particles()));
    CHECK(same_ledger(heap.ledger(), oracle.ledger()));
  }
}

// ---------------------------------------------------------------- (7) TC model

TEST_CASE("TC model: a dense, strongly inelastic gas runs to the end; without TC it stalls and says so") {
  EdScene scene;  // area fraction 0.6 in a small periodic box, alpha = 0.3
  scene.n = 150;
  scene.lx = 14;
  scene.ly = 14;
  scene.periodic_y = true;
  scene.restitution = 0.3;
  scene.check_overlaps = true;
  INFO("seed " << scene.seed);
  SUBCASE("TC on") {
    EdEngine e = scene.engine();
    const double t_end = 200;
    REQUIRE_NOTHROW(e.advance_to(t_end));
    const double temperature = kinetic_energy(e.particles()) / scene.n;
    std::printf("ED alpha = 0.3, area fraction 0.6, TC %.0e: %llu collisions, %llu made elastic, T %.3e at t = %g\n",
                e.settings().tc_time, (unsigned long long)e.ledger().pairs.contacts_begun,
                (unsigned long long)e.collisions_made_elastic(), temperature, e.time());
    CHECK(e.time() == t_end);
    CHECK(e.collisions_made_elastic() > 0);
    CHECK(e.collisions_made_elastic() < e.ledger().pairs.contacts_begun);
  }
  SUBCASE("TC off") {
    EdSettings s = scene.settings();
    s.tc_time = 0;
    EdEngine e(s, scene.initial());
    std::string message;
    try {
      e.advance_to(200);
    } catch (const std::runtime_error& error) {
      message = error.what();
    }
    std::printf("ED alpha = 0.3 without TC: %s\n", message.c_str());
    CHECK(message.find("stalled") != std::string::npos);
    CHECK(message.find('\n') == std::string::npos);
    CHECK(e.time() < 200);
  }
}

namespace {
// Three disks in a row: the first runs into the middle one, the third waits a little
// further. For alpha < 7 - 4 sqrt(3) = 0.072 the three collide infinitely often in finite
// time and end as one cluster (McNamara & Young, Phys. Fluids A 4, 496 (1992)).
Particles three_in_a_row() {
  Particles p;
  p.resize(3);
  p.x = {10, 12, 13.1};
  p.y = {5, 5, 5};
  p.vx = {1, 0, 0};
  p.vy = {0, 0, 0};
  return p;
}
}  // namespace

TEST_CASE("TC model: the three-disk collapse is cut short") {
  EdSettings s;
  s.box = {40, 10, true};
  s.restitution = 0.05;
  EdEngine with_tc(s, three_in_a_row());
  with_tc.advance_to(10);
  s.tc_time = 0;
  EdEngine without(s, three_in_a_row());
  without.advance_to(10);  // ends when round-off makes the three velocities equal
  const Particles& a = with_tc.particles();
  const Particles& b = without.particles();
  std::printf("ED three-disk collapse: %llu collisions with TC (%llu made elastic), %llu without; "
              "v without TC %.17g %.17g %.17g\n",
              (unsigned long long)with_tc.ledger().pairs.contacts_begun,
              (unsigned long long)with_tc.collisions_made_elastic(),
              (unsigned long long)without.ledger().pairs.contacts_begun, b.vx[0], b.vx[1], b.vx[2]);
  CHECK(with_tc.collisions_made_elastic() > 0);
  CHECK(without.collisions_made_elastic() == 0);
  // Without TC: a collapse, many collisions, one cluster moving at P / 3.
  CHECK(without.ledger().pairs.contacts_begun > 3 * with_tc.ledger().pairs.contacts_begun);
  for (int i = 0; i < 3; ++i) CHECK(std::abs(b.vx[i] - 1.0 / 3) < 1e-12);
  // With TC the cluster does not form: the disks keep different velocities.
  CHECK(std::abs(a.vx[2] - a.vx[0]) > 1e-6);
  CHECK(std::abs(momentum_x(a) - 1) < 1e-15);
}

// ---------------------------------------------------------------- (8) thermal wall

TEST_CASE("thermal wall through the engine: one hit per disk, outgoing v_y Rayleigh at T_wall") {
  // M disks in columns 1.5 apart, falling onto the floor from just above it with v_x = 0:
  // each hits the wall once before t_end and nothing else happens to it (no neighbor in
  // reach, the lid far out of reach), so its v_y at t_end is its thermal draw.
  constexpr std::size_t m = 20000;
  for (const double temperature : {1.0, 2.5}) {
    const std::uint64_t input_seed = 5, wall_seed = temperature == 1.0 ? 21 : 22;
    INFO("T " << temperature << " input seed " << input_seed << " wall seed " << wall_seed);
    std::mt19937_64 gen(input_seed);
    std::uniform_real_distribution<double> u01(0.0, 1.0);
    Particles p;
    p.resize(m);
    for (std::size_t i = 0; i < m; ++i) {
      p.x[i] = 1.5 * i + 0.5;
      p.y[i] = 0.5 + 0.01 * u01(gen);
      p.vx[i] = 0;
      p.vy[i] = -(0.5 + u01(gen));  // arrives before t = 0.02
    }
    EdSettings s;
    s.box = {1.5 * m, 4, false};
    s.bottom_rule = ThermalRule{.temperature = temperature, .rng = {.seed = wall_seed}};
    EdEngine e(s, p);
    e.advance_to(0.03);
    const Particles& out = e.particles();
    CHECK(e.ledger().bottom_wall_hits == m);
    CHECK(e.ledger().top_wall_hits == 0);
    CHECK(e.ledger().pairs.contacts_begun == 0);
    const ThermalRule rule{temperature, {wall_seed}};
    std::size_t not_the_draw = 0;
    double injected = 0;
    for (std::size_t i = 0; i < m; ++i) {
      // The first hit of disk i draws with counter 0: (seed, id, hit number).
      if (out.vy[i] != rule.outgoing_speed({.incoming = -p.vy[i], .id = out.id[i], .counter = 0})) ++not_the_draw;
      injected += 0.5 * (out.vy[i] * out.vy[i] - p.vy[i] * p.vy[i]);
    }
    CHECK(not_the_draw == 0);
    CHECK(out.vx == p.vx);
    CHECK(std::abs(e.ledger().bottom_wall_injected - injected) < 1e-9 * std::abs(injected));
    const double d = ks_distance(out.vy, RayleighCdf{temperature}), crit = ks_critical_1pct(m);
    const double d_wrong = ks_distance(out.vy, RayleighCdf{1.1 * temperature});
    std::printf("ED thermal wall T = %.1f, M = %zu: KS D = %.5f (1%% critical %.5f); against 1.1 T: %.5f\n",
                temperature, m, d, crit, d_wrong);
    CHECK(d < crit);
    CHECK(d_wrong > crit);  // the check has power
  }
}

// ---------------------------------------------------------------- bad input

TEST_CASE("bad settings and states are rejected with std::invalid_argument") {
  EdScene scene;
  scene.n = 50;
  auto rejects = [&](EdSettings s, Particles p) { CHECK_THROWS_AS(EdEngine(s, std::move(p)), std::invalid_argument); };
  for (const double alpha : {0.0, -0.5, 1.0000001, std::nan("")}) {
    INFO("alpha " << alpha);
    EdSettings s = scene.settings();
    s.restitution = alpha;
    rejects(s, scene.initial());
  }
  EdSettings s = scene.settings();
  s.tc_time = -1;
  rejects(s, scene.initial());
  s = scene.settings();
  s.bottom_rule = ThermalRule{.temperature = 0, .rng = {}};
  rejects(s, scene.initial());
  s = scene.settings();
  s.box.lx = 2.9;  // fewer than 3 cells across a periodic side
  rejects(s, two_disks(0.5, 1, 0, 0, 2, 1, 0, 0));
  s = scene.settings();
  s.box.periodic_y = true;
  s.box.ly = 2.5;
  rejects(s, two_disks(0.5, 1, 0, 0, 2, 1, 0, 0));
  s = scene.settings();
  rejects(s, two_disks(5, 5, 0, 0, 5.5, 5, 0, 0));  // overlapping
  rejects(s, two_disks(5, 0.3, 0, 0, 9, 5, 0, 0));  // through the floor
  Particles bad = two_disks(5, 5, 0, 0, 9, 5, 0, 0);
  bad.vy.pop_back();
  rejects(s, bad);
  try {
    EdEngine(s, two_disks(5, 5, 0, 0, 5.5, 5, 0, 0));
  } catch (const std::invalid_argument& error) {
    std::printf("rejected: %s\n", error.what());
  }
  EdEngine e(s, scene.initial());
  e.advance_to(1);
  CHECK_THROWS_AS(e.advance_to(0.5), std::invalid_argument);
}
