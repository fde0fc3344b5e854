// Hard cases for both engines: states and settings at the edges of what they accept. Each
// case asserts the invariants of support/dem_invariants.hpp (finite state, contact forces
// exactly the clamped law's, overlap bound, P_x, energy ledger, disks inside the box, one
// trajectory at 1 and 2 threads) and the physics of its scene, and prints the figures it
// judges. Longer versions are in hard_cases_long_test (label `validation`).
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>
#include <tuple>
#include <vector>

#include "shaker/contact/restitution_calibration.hpp"
#include "shaker/ed/ed_engine.hpp"
#include "support/dem_invariants.hpp"
#include "support/hard_scenes.hpp"
#include "support/small_scenes.hpp"

using namespace shaker;
using namespace shaker::testing;
using namespace shaker::testing::hard;

// ---------------------------------------------------------------- binary collisions

namespace {

// Two disks head-on along x in an empty periodic box: disk 0 on the left at +w/2, disk 1
// on the right at -w/2 (or disk 0 at w and disk 1 at rest, `at_rest`), the gap at the first
// position phase * dt * w, so that the contact begins `phase` of a step after it, as in
// discrete_restitution.
struct Binary {
  double restitution = 0;  // (v_1 - v_0) / w after separation
  RunFigures figures;
  bool order_kept = true;    // x_1 - x_0 > 0 at every step
  bool forces_apart = true;  // the force on each disk points away from the other
  std::uint64_t contacts = 0;
  std::uint64_t steps = 0;
  bool separated = false;
};

Binary head_on(const ContactSpec& spec, double w, double phase, bool at_rest = false) {
  const Box box{40, 40, true};
  const double gap = phase * spec.time_step() * w;
  const double v0 = at_rest ? w : 0.5 * w, v1 = at_rest ? 0 : -0.5 * w;
  auto e = periodic_engine(box, spec,
                           Scene().disk(20 - 0.5 * (1 + gap), 20, v0, 0).disk(20 + 0.5 * (1 + gap), 20, v1, 0).p);
  InvariantWatch<PeriodicBox> watch(e);
  Binary b;
  for (int k = 0; k < 100000 && !b.separated; ++k) {
    e.step();
    watch.check(e);
    const Particles& p = e.particles();
    const std::size_t l = index_of(p, 0), r = index_of(p, 1);
    const double dx = Box::minimum_image(p.x[r] - p.x[l], box.lx);
    b.order_kept = b.order_kept && dx > 0;
    b.forces_apart = b.forces_apart && p.fx[l] <= 0 && p.fx[r] >= 0 && p.fx[l] == -p.fx[r];
    b.separated = e.ledger().pairs.contacts_begun >= 1 && dx > 1;
  }
  const Particles& p = e.particles();
  // In free flight the half-step velocity is the velocity.
  b.restitution = (p.vx[index_of(p, 1)] - p.vx[index_of(p, 0)]) / w;
  b.figures = watch.figures();
  b.contacts = e.ledger().pairs.contacts_begun;
  b.steps = e.steps();
  return b;
}

// Phases spread over a step, none on a grid point.
constexpr double phases[] = {0.03, 0.19, 0.37, 0.5, 0.61, 0.78, 0.94};

// At every phase: the engine gives the discrete model's restitution (whose phase average
// the calibration set), the disks separate in order after one contact with the forces
// pushing them apart, the overlap stays below the oscillator's, and the ledger closes to
// second order: within 2% of the dissipated energy plus the spring's kink error (one
// collision at the lowest restitution reaches 1.1% at phase 0.5; a gas, averaging over
// phases, stays under the 1% of gas_ledger_bound), and by a factor of at least 3 closer at
// twice the steps per contact. Returns the fewest contact-steps any of the collisions
// spent with the clamp holding the force at zero.
std::uint64_t check_binary_over_phases(const char* what, const ContactSpec& spec, double w, bool at_rest = false) {
  const Calibration c = calibrate(spec);
  const ContactSpec fine{spec.restitution, spec.contact_time, 2 * spec.steps_per_contact};
  const double collision_energy = 0.25 * w * w;  // mu w^2 / 2
  double worst = 0, overlap = 0, mismatch = 0, mismatch_fine = 0, e2 = 0;
  std::uint64_t clamped = 0, fewest_clamped = std::numeric_limits<std::uint64_t>::max();
  for (const double phase : phases) {
    const Binary b = head_on(spec, w, phase, at_rest);
    const double model = discrete_restitution(c.law, spec.time_step(), phase, w);
    INFO(what << ": phase " << phase << " engine e " << b.restitution << " model " << model << " after " << b.steps
              << " steps");
    CHECK(b.separated);
    CHECK(b.contacts == 1);
    CHECK(b.order_kept);
    CHECK(b.forces_apart);
    CHECK(std::abs(b.restitution - model) < 1e-9);
    CHECK(b.restitution >= c.restitution.min - 1e-9);
    CHECK(b.restitution <= c.restitution.max + 1e-9);
    check_invariants(b.figures, binary_overlap_bound(w, spec),
                     2e-2 * b.figures.dissipated + kink_error(spec) * collision_energy);
    worst = std::max(worst, std::abs(b.restitution - model));
    overlap = std::max(overlap, b.figures.max_overlap);
    mismatch = std::max(mismatch, std::abs(b.figures.final_ledger_mismatch));
    mismatch_fine = std::max(mismatch_fine, std::abs(head_on(fine, w, phase, at_rest).figures.final_ledger_mismatch));
    clamped += b.figures.clamped;
    fewest_clamped = std::min(fewest_clamped, b.figures.clamped);
    e2 += b.restitution * b.restitution / std::size(phases);
  }
  std::printf("%s (alpha %.6g, w %g, t_c %g, t_c/dt %g): %zu phases, worst |e - model| %.2e, <e^2> %.6f "
              "(alpha^2 %.6f), max overlap %.5f (bound %.5f), worst ledger mismatch / collision energy %.2e "
              "(%.2e at t_c/dt %g), clamped contact-steps %llu\n",
              what, spec.restitution, w, spec.contact_time, spec.steps_per_contact, std::size(phases), worst, e2,
              spec.restitution * spec.restitution, overlap, binary_overlap_bound(w, spec),
              mismatch / collision_energy, mismatch_fine / collision_energy, fine.steps_per_contact,
              (unsigned long long)clamped);
  CHECK(mismatch > 3 * mismatch_fine);
  return fewest_clamped;
}

}  // namespace

// ---------------------------------------------------------------- near jamming

// initial_state's densest: a triangular lattice opened to 0.8, each disk free to move
// ~0.03 diameters. At T ~ 1 a disk meets a neighbor every ~0.03 time units, about a
// contact time: contacts overlap in time and a disk often has several at once. Enough
// disks that the force pass runs in parallel blocks (from 2048 disks with neighbors).
TEST_CASE("near jamming: area fraction 0.8 against the thermal wall") {
  const std::size_t n = 2750;
  const double lx = 60, ly = 45;
  const double phi = M_PI / 4 * n / (lx * ly);
  REQUIRE(phi <= max_area_fraction);
  REQUIRE(phi > max_area_fraction - 1e-3);
  const std::uint64_t seed = 3, steps = 2000;
  INFO("seed " << seed << " n " << n << " area fraction " << phi);
  auto make = [&](const ContactSpec& s) {
    return thermal_engine({lx, ly}, s, initial_state({n, 1.0, seed}, {lx, ly}), seed);
  };
  auto e = make(default_spec);
  InvariantWatch<ThermalBox> watch(e, false);
  for (std::uint64_t k = 1; k <= steps; ++k) {
    e.step();
    watch.check(e);
    const Particles& p = e.particles();
    // The per-step audit reads the engine's list; every 500 steps one over all pairs
    // checks that the list holds every touching pair.
    if (k % 500 == 0) {
      const PairAudit all = audit_all_pairs(p, e.settings().box, e.law());
      const PairAudit listed = audit_listed_pairs(p, e.settings().box, e.law(), e.neighbor_list());
      CHECK(all.contacts == listed.contacts);
      CHECK(all.max_overlap == listed.max_overlap);
    }
  }
  const RunFigures& f = watch.figures();
  f.print("near jamming, area fraction 0.8");
  const Ledger& l = e.ledger();
  std::printf("near jamming: %llu contacts begun, %llu bottom hits, fastest disk %.3f\n",
              (unsigned long long)l.pairs.contacts_begun, (unsigned long long)l.bottom_wall_hits, f.fastest);
  CHECK(l.pairs.contacts_begun > 10 * n);
  CHECK(l.bottom_wall_hits > 0);
  CHECK(f.clamped > 0);
  // Two of the fastest disks head-on would overlap by gas_overlap_bound; in
  // the crowd a disk is pressed by several at once: the stated bound is twice that.
  const double overlap_bound = 2 * gas_overlap_bound(f, default_spec);
  check_invariants(f, overlap_bound, gas_ledger_bound(f, default_spec, l.pairs.contacts_begun, 1.0));
  // The mismatch is the integrator's: at twice the steps per contact it falls by more
  // than 3 (4 for a second-order error; measured 8.3 here and 4.7 at seed 4, part of it
  // the spring's kink error, which falls as (dt / t_c)^3 at alpha = 1).
  auto fine = make({default_restitution, default_tc, 2 * default_steps});
  const RunFigures g = watched_run(fine, 2 * steps, 2 * steps, false);
  const double coarse_share = std::abs(f.final_ledger_mismatch) / f.dissipated;
  const double fine_share = std::abs(g.final_ledger_mismatch) / g.dissipated;
  std::printf("near jamming: max overlap %.4f (bound %.4f); ledger mismatch / dissipated %.3e at t_c/dt = 20, "
              "%.3e at 40 (ratio %.2f)\n",
              f.max_overlap, overlap_bound, coarse_share, fine_share, coarse_share / fine_share);
  CHECK(coarse_share / fine_share > 3);
  check_digests("near jamming", [&] { return make(default_spec); }, 500);
}

// ---------------------------------------------------------------- restitution extremes

// lowest_restitution(20) = 0.058: a dashpot at the close-packed stability limit, strong
// enough that every contact ends with the clamp holding the force at zero.
TEST_CASE("the most inelastic grains the calibration accepts at 20 steps per contact") {
  const double alpha = lowest_restitution(default_steps);
  const ContactSpec spec{alpha, default_tc, default_steps};
  std::printf("lowest restitution at t_c/dt = 20: %.6f\n", alpha);
  CHECK_NOTHROW(calibrate(spec));
  CHECK_THROWS_AS(calibrate({alpha * (1 - 1e-3), default_tc, default_steps}), std::invalid_argument);
  SUBCASE("binary collisions") {
    CHECK(check_binary_over_phases("lowest restitution, head-on", spec, 2.0) > 0);
  }
  SUBCASE("a gas heated from below cools into a cluster") {
    const std::size_t n = 400;
    const double lx = 20, ly = 40;
    const std::uint64_t seed = 5, steps = 10000;
    INFO("seed " << seed);
    auto make = [&] { return thermal_engine({lx, ly}, spec, initial_state({n, 1.0, seed}, {lx, ly}), seed); };
    auto e = make();
    const RunFigures f = watched_run(e, steps, 10);
    f.print("lowest restitution gas");
    const std::uint64_t contacts = e.ledger().pairs.contacts_begun;
    std::printf("lowest restitution gas: %llu contacts begun, %llu bottom hits\n", (unsigned long long)contacts,
                (unsigned long long)e.ledger().bottom_wall_hits);
    CHECK(contacts > n);
    CHECK(f.clamped > 0);
    // Each collision keeps ~0.3% of its normal energy: most of the initial energy is gone.
    CHECK(f.energy < 0.5 * f.initial_energy + f.injected);
    check_invariants(f, gas_overlap_bound(f, spec), gas_ledger_bound(f, spec, contacts, 1.0));
    check_digests("lowest restitution gas", make, 2000);
  }
}

// q = 1e-5: a loss per collision (4e-5 of the normal energy) well below the spring's
// phase spread (5e-4), which the calibration averages out.
TEST_CASE("nearly elastic grains, q = 1e-5") {
  const double alpha = 1 - 2e-5;
  const ContactSpec spec{alpha, default_tc, default_steps};
  const Calibration c = calibrate(spec);
  std::printf("alpha 1 - 2e-5: gamma %.4e, <e> %.10f, <e^2> %.10f, spread fraction %.2e, warning: %s\n",
              c.law.damping, c.restitution.mean, c.restitution.mean_square, c.spread_fraction,
              c.warning ? c.warning->c_str() : "none");
  CHECK(c.law.damping > 0);
  CHECK(std::abs(c.restitution.mean_square - alpha * alpha) < 1e-12);
  SUBCASE("binary collisions") { check_binary_over_phases("q = 1e-5, head-on", spec, 2.0); }
  SUBCASE("a gas heated from below") {
    const std::size_t n = 300;
    const double lx = 20, ly = 50;
    const std::uint64_t seed = 9, steps = 20000;
    INFO("seed " << seed);
    auto make = [&] { return thermal_engine({lx, ly}, spec, initial_state({n, 1.0, seed}, {lx, ly}), seed); };
    auto e = make();
    const RunFigures f = watched_run(e, steps, 10);
    f.print("q = 1e-5 gas");
    const std::uint64_t contacts = e.ledger().pairs.contacts_begun;
    const double bound = gas_ledger_bound(f, spec, contacts, 1.0);
    std::printf("q = 1e-5 gas: %llu contacts begun, final ledger mismatch %.3e, bound %.3e\n",
                (unsigned long long)contacts, f.final_ledger_mismatch, bound);
    CHECK(contacts > n);
    check_invariants(f, gas_overlap_bound(f, spec), bound);
    check_digests("q = 1e-5 gas", make, 2000);
  }
}

// ---------------------------------------------------------------- fast impacts


// The wall's thermal speed is sqrt(T_wall / m) = 1; impacts at 20 are five times the
// scenarios' fastest expected impact (4 sqrt(T)), at the default t_c = 0.02.
TEST_CASE("impacts at 20 times the wall's thermal speed, at the default stiffness") {
  const double w = 20;
  SUBCASE("head-on, both disks moving") { check_binary_over_phases("w = 20, head-on", default_spec, w); }
  SUBCASE("onto a disk at rest") { check_binary_over_phases("w = 20, onto a disk at rest", default_spec, w, true); }
  SUBCASE("oblique, impact parameter 0.6") {
    const double b = 0.6, normal_speed = w * std::sqrt(1 - b * b);
    const Box box{40, 40, true};
    auto e = periodic_engine(box, default_spec, Scene().disk(17, 20 - 0.5 * b, w, 0).disk(20, 20 + 0.5 * b, 0, 0).p);
    InvariantWatch<PeriodicBox> watch(e);
    const double l0 = angular_momentum(e.particles());
    double l_change = 0;
    bool separated = false;
    for (int k = 0; k < 1000 && !separated; ++k) {
      e.step();
      watch.check(e);
      l_change = std::max(l_change, std::abs(angular_momentum(e.particles()) - l0));
      separated = e.ledger().pairs.contacts_begun > 0 && squared_distance(e.particles(), box, 0, 1) > 1;
    }
    const Particles& p = e.particles();
    const std::size_t struck = index_of(p, 1);
    const RunFigures& f = watch.figures();
    f.print("w = 20, oblique, b = 0.6");
    std::printf("w = 20 oblique: struck disk leaves at (%.4f, %.4f); |dL| %.2e of %.2f\n", p.vx[struck],
                p.vy[struck], l_change, std::abs(l0));
    CHECK(separated);
    CHECK(e.ledger().pairs.contacts_begun == 1);
    // Pushed away from the striker, which passed below it: up, and forward.
    CHECK(p.vy[struck] > 0);
    CHECK(p.vx[struck] > 0);
    CHECK(l_change < 1e-12 * w * 20);
    check_invariants(f, binary_overlap_bound(normal_speed, default_spec),
                     2e-2 * f.dissipated + kink_error(default_spec) * 0.25 * normal_speed * normal_speed);
  }
  SUBCASE("onto a disk resting on the elastic floor") {
    // The floor holds the lower disk, so the striker meets a mass it cannot move: reduced
    // mass 1, not 1/2, and the overlap reaches sqrt(2) w t_c / pi.
    const Box box{20, 10};
    const double gap = 0.37 * default_spec.time_step() * w;
    auto e = elastic_engine(box, default_spec, Scene().disk(10, 0.5, 0, 0).disk(10, 1.5 + gap, 0, -w).p);
    const RunFigures f = watched_run(e, 300);
    const Particles& p = e.particles();
    const std::size_t lower = index_of(p, 0), upper = index_of(p, 1);
    f.print("w = 20 onto a disk on the elastic floor");
    const double bound = std::sqrt(2.0) * w * default_tc / M_PI * overshoot(default_spec);
    std::printf("w = 20 onto a disk on the floor: max overlap %.4f (bound sqrt(2) w t_c / pi = %.4f), %llu floor "
                "hits, striker leaves at %.4f\n",
                f.max_overlap, bound, (unsigned long long)e.ledger().bottom_wall_hits, p.vy[upper]);
    CHECK(e.ledger().pairs.contacts_begun == 1);
    CHECK(e.ledger().bottom_wall_hits > 0);
    CHECK(p.vy[upper] > 0);
    CHECK(p.vy[upper] > p.vy[lower]);  // no further contact
    check_invariants(f, bound, 2e-2 * f.dissipated + kink_error(default_spec) * f.initial_energy);
  }
}

// Overlaps of 0.5 and more let a third disk into the pair and disks pass through each
// other; the watchdog stops the run at the step where the limit is passed. Head-on at
// w = 20 with t_c from 0.1 (would reach 0.64) to 0.4 (2.5, far beyond passing through).
TEST_CASE("a contact too soft for a 20x impact stops the run before the disks pass through each other") {
  const double w = 20;
  for (const double tc : {0.1, 0.2, 0.4}) {
    const ContactSpec spec{default_restitution, tc, default_steps};
    const double dt = spec.time_step(), gap = 0.37 * dt * w;
    const Box box{40, 40, true};
    auto e = periodic_engine(
        box, spec, Scene().disk(20 - 0.5 * (1 + gap), 20, 0.5 * w, 0).disk(20 + 0.5 * (1 + gap), 20, -0.5 * w, 0).p);
    std::string message;
    bool order_kept = true;
    double previous_overlap = 0, overlap = 0;
    for (int k = 0; k < 1000 && message.empty(); ++k) {
      previous_overlap = overlap;
      try {
        e.step();
      } catch (const WatchdogError& error) {
        message = error.what();
      }
      const Particles& p = e.particles();
      const double dx = Box::minimum_image(p.x[index_of(p, 1)] - p.x[index_of(p, 0)], box.lx);
      order_kept = order_kept && dx > 0;
      overlap = 1 - std::abs(dx);
    }
    INFO("t_c " << tc << ": " << message);
    std::printf("t_c %g (would overlap by w t_c / pi = %.3f): stopped at step %llu, overlap %.4f after %.4f; %s\n", tc,
                w * tc / M_PI, (unsigned long long)e.steps(), overlap, previous_overlap, message.c_str());
    REQUIRE(!message.empty());
    CHECK(order_kept);
    // Stopped at the first step past the limit, which it passed by less than a step's approach.
    CHECK(overlap > 0.5);
    CHECK(previous_overlap <= 0.5);
    CHECK(overlap - 0.5 < w * dt);
    CHECK(message.find("step " + std::to_string(e.steps())) != std::string::npos);
    CHECK((message.find("disks 0 and 1") != std::string::npos || message.find("disks 1 and 0") != std::string::npos));
    CHECK(message.find('\n') == std::string::npos);
  }
  SUBCASE("a tighter limit is honoured as set") {
    // At the default stiffness the w = 20 impact overlaps by 0.127: a limit of 0.1 stops it.
    DemSettings s = settings_for({40, 40, true}, default_spec);
    s.overlap_limit = 0.1;
    PeriodicBox e(s, law_for(default_spec), Scene().disk(19.5, 20, 0.5 * w, 0).disk(20.5 + 1e-3, 20, -0.5 * w, 0).p);
    CHECK_THROWS_AS(e.run(200), WatchdogError);
    CHECK(1 - std::sqrt(squared_distance(e.particles(), s.box, 0, 1)) > 0.1);
  }
}

// ---------------------------------------------------------------- many-body contacts

// Six disks on a hexagon around a seventh, all moving inward at v. The ring's side equals
// its radius, so the six centre contacts and the six ring contacts close together, each by
// the same overlap d; the radial mode has stiffness 2k on unit mass, so d reaches
// v / sqrt(2k) = v t_c / pi, as for a binary collision. By symmetry the centre disk feels
// no net force and the ring leaves as a ring.
TEST_CASE("a disk squeezed by a hexagonal ring of six") {
  for (const double v : {1.0, 20.0}) {
    const Box box{40, 40, true};
    const double gap = 0.37 * default_spec.time_step() * v, radius = 1 + gap;
    Scene scene;
    scene.disk(20, 20, 0, 0);
    for (int k = 0; k < 6; ++k) {
      const double c = std::cos(k * M_PI / 3), s = std::sin(k * M_PI / 3);
      scene.disk(20 + radius * c, 20 + radius * s, -v * c, -v * s);
    }
    auto e = periodic_engine(box, default_spec, scene.p);
    InvariantWatch<PeriodicBox> watch(e);
    const double l0 = angular_momentum(e.particles());
    double l_change = 0, centre_speed = 0;
    bool dispersed = false;
    for (int k = 0; k < 2000 && !dispersed; ++k) {
      e.step();
      watch.check(e);
      const Particles& p = e.particles();
      l_change = std::max(l_change, std::abs(angular_momentum(p) - l0));
      centre_speed = std::max(centre_speed, speed_of(p, index_of(p, 0)));
      dispersed = e.ledger().pairs.contacts_begun > 0 && audit_all_pairs(p, box, e.law()).contacts == 0;
    }
    const Particles& p = e.particles();
    double radial_min = 1e300, radial_max = -1e300, tangential = 0;
    for (std::uint32_t id = 1; id <= 6; ++id) {
      const std::size_t i = index_of(p, id);
      const double c = std::cos((id - 1) * M_PI / 3), s = std::sin((id - 1) * M_PI / 3);
      const double radial = p.vx[i] * c + p.vy[i] * s;
      radial_min = std::min(radial_min, radial);
      radial_max = std::max(radial_max, radial);
      tangential = std::max(tangential, std::abs(-p.vx[i] * s + p.vy[i] * c));
    }
    const RunFigures& f = watch.figures();
    INFO("v " << v);
    f.print(v == 1 ? "hexagonal squeeze, v = 1" : "hexagonal squeeze, v = 20");
    std::printf("hexagonal squeeze, v = %g: %llu contacts, max overlap %.5f (bound v t_c / pi %.5f), ring leaves at "
                "%.6f to %.6f (ratio %.4f), tangential %.1e, centre speed %.1e, |dL| %.1e\n",
                v, (unsigned long long)e.ledger().pairs.contacts_begun, f.max_overlap,
                binary_overlap_bound(v, default_spec), radial_min, radial_max, radial_max / v, tangential,
                centre_speed, l_change);
    REQUIRE(dispersed);
    CHECK(e.ledger().pairs.contacts_begun == 12);
    CHECK(radial_min > 0);
    CHECK(radial_max - radial_min < 1e-9 * v);
    CHECK(tangential < 1e-9 * v);
    CHECK(centre_speed < 1e-9 * v);
    CHECK(l_change < 1e-12 * v * 20 * 7);
    // Total energy 3 v^2 passes through the contacts once.
    check_invariants(f, binary_overlap_bound(v, default_spec),
                     2e-2 * f.dissipated + kink_error(default_spec) * f.initial_energy);
  }
}

// A striker runs into a row of five touching disks (centres exactly one diameter apart,
// so no force until it arrives). With soft contacts the pulse spreads, but the momentum
// must come out at the far end: the row ends ordered, with velocities rising along it, so
// that no pair meets again.
TEST_CASE("Newton's cradle: a touching row hit at one end") {
  for (const bool elastic : {true, false}) {
    const ContactSpec spec{elastic ? 1.0 : default_restitution, default_tc, default_steps};
    const double v = 1, gap = 0.37 * spec.time_step() * v;
    const Box box{40, 40, true};
    Scene scene;
    scene.disk(9 - gap, 20, v, 0);
    for (int k = 0; k < 5; ++k) scene.disk(10.0 + k, 20, 0, 0);
    auto e = periodic_engine(box, spec, scene.p, !elastic);
    InvariantWatch<PeriodicBox> watch(e);
    bool ordered = true, done = false;
    std::vector<double> v_row(6);
    for (int k = 0; k < 20000 && !done; ++k) {
      e.step();
      watch.check(e);
      const Particles& p = e.particles();
      for (std::uint32_t id = 0; id + 1 < 6; ++id) ordered = ordered && p.x[index_of(p, id)] < p.x[index_of(p, id + 1)];
      for (std::uint32_t id = 0; id < 6; ++id) v_row[id] = p.vx[index_of(p, id)];
      done = e.ledger().pairs.contacts_begun > 0 && audit_all_pairs(p, box, e.law()).contacts == 0 &&
             std::is_sorted(v_row.begin(), v_row.end());
    }
    const RunFigures& f = watch.figures();
    const char* what = elastic ? "Newton's cradle, conservative spring" : "Newton's cradle, alpha 0.96";
    f.print(what);
    std::printf("%s: %llu contacts, velocities along the row %.4f %.4f %.4f %.4f %.4f %.4f (sum %.15f)\n", what,
                (unsigned long long)e.ledger().pairs.contacts_begun, v_row[0], v_row[1], v_row[2], v_row[3], v_row[4],
                v_row[5], v_row[0] + v_row[1] + v_row[2] + v_row[3] + v_row[4] + v_row[5]);
    REQUIRE(done);
    CHECK(ordered);
    CHECK(std::abs(v_row[0] + v_row[1] + v_row[2] + v_row[3] + v_row[4] + v_row[5] - v) < 1e-13);
    // The far disk leaves fastest, with most of the momentum; the rest recoil slowly.
    CHECK(std::max_element(v_row.begin(), v_row.end()) == v_row.end() - 1);
    CHECK(v_row[5] > 0.75 * v);
    // Five contacts pass the energy on, each with its own kink error.
    check_invariants(f, energy_overlap_bound(f.initial_energy, spec, e.law()),
                     2e-2 * f.dissipated + 5 * kink_error(spec) * f.initial_energy);
  }
}

// A disk on the floor between two others on the floor, with more resting on them: every
// contact exactly at touching, and nothing moves; then two sent down onto the middle one,
// which is pressed into the floor while it pushes the two at its sides.
TEST_CASE("a disk touching the wall and neighbors at once") {
  const Box box{20, 10};
  SUBCASE("at rest and touching on the thermal floor: nothing moves") {
    // A square patch, so that every touching distance is exactly 1 (r^2 < 1 is a contact):
    // no force, and a disk on the contact plane with v_y = 0 does not reach the wall.
    Scene scene;
    for (const double y : {0.5, 1.5})
      for (const double x : {9.0, 10.0, 11.0}) scene.disk(x, y, 0, 0);
    auto e = thermal_engine(box, default_spec, scene.p);
    const RunFigures f = watched_run(e, 2000, 100);
    const Particles& p = e.particles();
    bool unchanged = true;
    for (std::uint32_t id = 0; id < 6; ++id) {
      const std::size_t i = index_of(p, id);
      unchanged = unchanged && p.x[i] == scene.p.x[id] && p.y[i] == scene.p.y[id] && p.vx[i] == 0 && p.vy[i] == 0;
    }
    f.print("wall and neighbors at rest");
    CHECK(unchanged);
    CHECK(e.ledger().bottom_wall_hits == 0);
    CHECK(e.ledger().pairs.contacts_begun == 0);
    check_invariants(f, 1e-300, 0);
  }
  SUBCASE("two sent down at v = 2 onto the middle one, on the elastic floor") {
    // Triangular pockets: the upper two each touch the middle disk and one side disk.
    const double v = 2, h = std::sqrt(3.0) / 2;
    Scene scene;
    scene.disk(10, 0.5, 0, 0).disk(9, 0.5, 0, 0).disk(11, 0.5, 0, 0);
    scene.disk(9.5, 0.5 + h, 0, -v).disk(10.5, 0.5 + h, 0, -v);
    auto e = elastic_engine(box, default_spec, scene.p);
    const RunFigures f = watched_run(e, 3000);
    const Particles& p = e.particles();
    auto at = [&](std::uint32_t id) { return index_of(p, id); };
    // Mirror images about x = 10: disks 1 and 2, 3 and 4; disk 0 on the axis.
    const double asymmetry = std::max({std::abs(p.x[at(0)] - 10), std::abs(p.vx[at(0)]),
                                       std::abs((p.x[at(1)] - 10) + (p.x[at(2)] - 10)),
                                       std::abs(p.vx[at(1)] + p.vx[at(2)]), std::abs(p.y[at(1)] - p.y[at(2)]),
                                       std::abs((p.x[at(3)] - 10) + (p.x[at(4)] - 10)),
                                       std::abs(p.vy[at(3)] - p.vy[at(4)])});
    f.print("wall and neighbors, two sent down");
    std::printf("wall and neighbors: %llu contacts, %llu floor hits, asymmetry %.1e, side disks leave at %.4f, "
                "upper at %.4f\n",
                (unsigned long long)e.ledger().pairs.contacts_begun, (unsigned long long)e.ledger().bottom_wall_hits,
                asymmetry, p.vx[at(2)], p.vy[at(3)]);
    CHECK(e.ledger().pairs.contacts_begun >= 4);
    CHECK(e.ledger().bottom_wall_hits > 0);
    CHECK(asymmetry < 1e-9);
    CHECK(p.vx[at(2)] > 0);  // the side disks are pushed out along the floor
    CHECK(p.vy[at(3)] > 0);  // and the upper ones thrown back
    // The ledger of a disk pressed onto a wall is first order in dt: its own case below.
    check_invariants(f, energy_overlap_bound(f.initial_energy, default_spec, e.law()),
                     std::numeric_limits<double>::infinity());
  }
}

// A striker passing a disk at rest at impact parameter b just under 1. Repulsive forces
// only widen the passing distance, so the overlap never exceeds 1 - b; and the normal
// speed at touching, v sqrt(1 - b^2), bounds it as for a head-on collision.
TEST_CASE("grazing contacts") {
  const Box box{40, 40, true};
  const double v = 1;
  auto pass = [&](const ContactSpec& spec, double b) {
    auto e = periodic_engine(box, spec, Scene().disk(14, 20 - 0.5 * b, v, 0).disk(20, 20 + 0.5 * b, 0, 0).p);
    InvariantWatch<PeriodicBox> watch(e);
    const double l0 = angular_momentum(e.particles());
    double l_change = 0;
    const auto steps = static_cast<std::uint64_t>(std::llround(12 / spec.time_step()));
    for (std::uint64_t k = 0; k < steps; ++k) {
      e.step();
      watch.check(e);
      l_change = std::max(l_change, std::abs(angular_momentum(e.particles()) - l0));
    }
    return std::tuple{watch.figures(), e.particles(), e.ledger().pairs.contacts_begun, l_change};
  };
  for (const double b : {1 - 1e-2, 1 - 1e-5, 1 - 1e-9, 1.0}) {
    const auto [f, p, contacts, l_change] = pass(default_spec, b);
    const std::size_t striker = index_of(p, 0), struck = index_of(p, 1);
    const double normal_energy = 0.25 * v * v * (1 - b * b);
    INFO("b = 1 - " << 1 - b << ", " << contacts << " contacts");
    std::printf("grazing at b = 1 - %.0e: %llu contacts, max overlap %.3e (1 - b = %.3e), struck disk leaves at "
                "(%.3e, %.3e), |dL| %.1e, ledger mismatch / normal energy %.2e\n",
                1 - b, (unsigned long long)contacts, f.max_overlap, 1 - b, p.vx[struck], p.vy[struck], l_change,
                normal_energy > 0 ? f.final_ledger_mismatch / normal_energy : 0.0);
    CHECK(contacts <= 1);
    CHECK(f.max_overlap <= (1 - b) * (1 + 1e-6) + 1e-15);
    CHECK(l_change < 1e-11);
    if (contacts == 0) {
      // Untouched: the velocities are exactly what they were.
      CHECK(p.vx[striker] == v);
      CHECK(p.vy[striker] == 0);
      CHECK(p.vx[struck] == 0);
      CHECK(p.vy[struck] == 0);
    } else {
      CHECK(p.vy[struck] > 0);  // pushed away from the striker, which passes below
      CHECK(p.vy[striker] == -p.vy[struck]);
    }
    // A sliding contact is not the head-on oscillation whose kink error kink_error
    // quotes (measured 3e-3 of the normal energy at b = 1 - 1e-2): 1% of it, and the
    // second-order fall checked below.
    check_invariants(f, std::max(1e-300, binary_overlap_bound(v * std::sqrt(1 - b * b), default_spec)),
                     2e-2 * f.dissipated + 1e-2 * normal_energy + 1e-15);
  }
  const double b = 1 - 1e-2;
  const double coarse = std::abs(std::get<0>(pass(default_spec, b)).final_ledger_mismatch);
  const double fine =
      std::abs(std::get<0>(pass({default_restitution, default_tc, 2 * default_steps}, b)).final_ledger_mismatch);
  std::printf("grazing at b = 1 - 1e-2: ledger mismatch %.3e at t_c/dt = 20, %.3e at 40\n", coarse, fine);
  CHECK(coarse > 3 * fine);
}

// ---------------------------------------------------------------- boundaries

// Disks on the periodic seam: a collision across it must be the collision in the middle
// of the box, and a disk on it stays within the box's reach.
TEST_CASE("disks on the periodic seam") {
  const double lx = 20, w = 2, phase = 0.37;
  const Box box{lx, 20, true};
  const double dt = default_spec.time_step(), gap = phase * dt * w;
  const double model = discrete_restitution(calibrate(default_spec).law, dt, phase, w);
  // Head-on along x; disk 0 on the right moving left.
  auto collide = [&](const char* what, double x_right, double x_left) {
    auto e = periodic_engine(box, default_spec, Scene().disk(x_right, 10, -0.5 * w, 0).disk(x_left, 10, 0.5 * w, 0).p);
    InvariantWatch<PeriodicBox> watch(e);
    bool order_kept = true, separated = false;
    for (int k = 0; k < 1000 && !separated; ++k) {
      e.step();
      watch.check(e);
      const Particles& p = e.particles();
      const double dx = Box::minimum_image(p.x[index_of(p, 0)] - p.x[index_of(p, 1)], lx);
      order_kept = order_kept && dx > 0;
      separated = e.ledger().pairs.contacts_begun > 0 && dx > 1;
    }
    const Particles& p = e.particles();
    const double e_out = (p.vx[index_of(p, 0)] - p.vx[index_of(p, 1)]) / w;
    const RunFigures& f = watch.figures();
    double outside = 0;  // of [0, lx], once wrapped by the digest's rule
    for (double x : p.x) outside = std::max({outside, -Box::wrap(x, lx), Box::wrap(x, lx) - lx});
    INFO(what);
    std::printf("%s: e %.12f (model %.12f), %llu contacts, %llu list builds, x stray %.2e\n", what, e_out, model,
                (unsigned long long)e.ledger().pairs.contacts_begun, (unsigned long long)e.ledger().neighbor_builds,
                f.x_stray);
    CHECK(separated);
    CHECK(order_kept);
    CHECK(e.ledger().pairs.contacts_begun == 1);
    CHECK(std::abs(e_out - model) < 1e-9);
    CHECK(outside == 0);
    check_invariants(f, binary_overlap_bound(w, default_spec),
                     2e-2 * f.dissipated + kink_error(default_spec) * 0.25 * w * w);
  };
  SUBCASE("one disk starting at x = 0") { collide("across the seam from x = 0", 0.0, lx - 1 - gap); }
  SUBCASE("one disk starting at x = nextafter(lx, 0)") {
    const double x = std::nextafter(lx, 0.0);
    collide("across the seam from x = nextafter(lx, 0)", x + 1 + gap - lx, x);
  }
  SUBCASE("both on the seam, one at x = 0 and one at nextafter(lx, 0), colliding along y") {
    const double x = std::nextafter(lx, 0.0);
    auto e = periodic_engine(box, default_spec, Scene().disk(0, 10, 0, 0.5 * w).disk(x, 11 + gap, 0, -0.5 * w).p);
    InvariantWatch<PeriodicBox> watch(e);
    bool separated = false;
    for (int k = 0; k < 1000 && !separated; ++k) {
      e.step();
      watch.check(e);
      separated = e.ledger().pairs.contacts_begun > 0 && squared_distance(e.particles(), box, 0, 1) > 1;
    }
    const Particles& p = e.particles();
    const double e_out = (p.vy[index_of(p, 1)] - p.vy[index_of(p, 0)]) / w;
    std::printf("on the seam, along y: e %.12f (model %.12f), v_x %.1e %.1e\n", e_out, model, p.vx[0], p.vx[1]);
    CHECK(separated);
    CHECK(e.ledger().pairs.contacts_begun == 1);
    // The line of centres is one rounding step off vertical: the collision is the model's.
    CHECK(std::abs(e_out - model) < 1e-9);
    CHECK(std::abs(p.vx[0]) < 1e-12);
    check_invariants(watch.figures(), binary_overlap_bound(w, default_spec),
                     2e-2 * watch.figures().dissipated + kink_error(default_spec) * 0.25 * w * w);
  }
  SUBCASE("both on the seam at rest, touching across it: nothing moves") {
    const double x = std::nextafter(lx, 0.0);
    auto e = periodic_engine(box, default_spec, Scene().disk(0, 10, 0, 0).disk(x, 11, 0, 0).p);
    e.run(1000);
    const Particles& p = e.particles();
    CHECK(e.neighbor_list().pairs() == 1);
    CHECK(e.ledger().pairs.contacts_begun == 0);
    CHECK(p.x[index_of(p, 0)] == 0);
    CHECK(p.x[index_of(p, 1)] == x);
    CHECK(p.vx == std::vector<double>{0, 0});
    CHECK(p.vy == std::vector<double>{0, 0});
  }
}

// Disks exactly on a wall's contact plane (y = 1/2, y = ly - 1/2).
TEST_CASE("disks exactly at contact with a wall") {
  const Box box{20, 10};
  SUBCASE("sliding along the floor and the lid: never a hit") {
    auto e = thermal_engine(box, default_spec, Scene().disk(5, 0.5, 0.7, 0).disk(12, 9.5, -0.3, 0).p);
    const RunFigures f = watched_run(e, 5000, 100);
    const Particles& p = e.particles();
    CHECK(e.ledger().bottom_wall_hits + e.ledger().top_wall_hits == 0);
    CHECK(p.y[index_of(p, 0)] == 0.5);
    CHECK(p.y[index_of(p, 1)] == 9.5);
    CHECK(p.vx[index_of(p, 0)] == 0.7);
    CHECK(p.vy[index_of(p, 0)] == 0);
    check_invariants(f, 1e-300, 0);
  }
  SUBCASE("leaving the contact plane: never a hit") {
    auto e = thermal_engine(box, default_spec, Scene().disk(5, 0.5, 0, 1).disk(12, 9.5, 0, -1).p);
    e.run(100);
    CHECK(e.ledger().bottom_wall_hits + e.ledger().top_wall_hits == 0);
  }
  SUBCASE("arriving from the contact plane: hit at the first step, booked exactly") {
    auto e = thermal_engine(box, default_spec, Scene().disk(5, 0.5, 0.2, -1).disk(12, 9.5, 0, 1).p);
    const double k0 = kinetic_energy(e);
    e.step();
    const Particles& p = e.particles();
    const std::size_t floor = index_of(p, 0), lid = index_of(p, 1);
    const double dt = default_spec.time_step();
    std::printf("from the contact plane: floor returns v_y %.6f, lid %.6f; injected %.6f\n", p.vy[floor], p.vy[lid],
                e.ledger().bottom_wall_injected);
    CHECK(e.ledger().bottom_wall_hits == 1);
    CHECK(e.ledger().top_wall_hits == 1);
    // Left the floor at the start of the step with the drawn speed; the lid mirrors.
    CHECK(p.y[floor] == doctest::Approx(0.5 + p.vy[floor] * dt).epsilon(1e-14));
    CHECK(p.vy[lid] == -1);
    CHECK(p.y[lid] == doctest::Approx(9.5 - dt).epsilon(1e-14));
    CHECK(p.vx[floor] == 0.2);
    CHECK(kinetic_energy(e) - k0 == doctest::Approx(e.ledger().bottom_wall_injected).epsilon(1e-12));
  }
  SUBCASE("two disks on the floor colliding along it: the floor takes no part") {
    const double w = 2, gap = 0.37 * default_spec.time_step() * w;
    auto e = thermal_engine(box, default_spec, Scene().disk(5, 0.5, 0.5 * w, 0).disk(6 + gap, 0.5, -0.5 * w, 0).p);
    const RunFigures f = watched_run(e, 200);
    const Particles& p = e.particles();
    CHECK(e.ledger().pairs.contacts_begun == 1);
    CHECK(e.ledger().bottom_wall_hits == 0);
    CHECK(p.y == std::vector<double>{0.5, 0.5});
    CHECK(p.vy == std::vector<double>{0, 0});
    check_invariants(f, binary_overlap_bound(w, default_spec),
                     2e-2 * f.dissipated + kink_error(default_spec) * 0.25 * w * w);
  }
}

// ---------------------------------------------------------------- sizes and shapes

TEST_CASE("one disk and two disks") {
  SUBCASE("one disk between the thermal floor and the lid") {
    const Box box{20, 10};
    auto make = [&] { return thermal_engine(box, default_spec, Scene().disk(3, 4, 0.37, -1.3).p); };
    auto e = make();
    const RunFigures f = watched_run(e, 100000, 10);
    const Particles& p = e.particles();
    f.print("one disk, thermal floor");
    std::printf("one disk: %llu floor hits, %llu lid hits, injected %.4f\n",
                (unsigned long long)e.ledger().bottom_wall_hits, (unsigned long long)e.ledger().top_wall_hits,
                e.ledger().bottom_wall_injected);
    CHECK(e.ledger().bottom_wall_hits >= 3);
    CHECK(e.ledger().top_wall_hits >= 3);
    CHECK(p.vx[0] == 0.37);  // the walls keep v_x, and there is nothing else
    CHECK(e.neighbor_list().neighbors.empty());
    // Without contacts the ledger is the walls' and exact.
    check_invariants(f, 1e-300, 1e-12 * (f.initial_energy + std::abs(f.injected)));
    check_digests("one disk", make, 20000);
  }
  SUBCASE("one disk in a periodic box: free flight, wrapped") {
    const Box box{20, 20, true};
    auto e = periodic_engine(box, default_spec, Scene().disk(19.9, 0.05, 0.37, -0.81).p);
    const RunFigures f = watched_run(e, 100000, 100);
    const Particles& p = e.particles();
    const double t = e.time();
    CHECK(p.vx[0] == 0.37);
    CHECK(p.vy[0] == -0.81);
    CHECK(Box::wrap(p.x[0], box.lx) == doctest::Approx(Box::wrap(19.9 + 0.37 * t, box.lx)).epsilon(1e-11));
    CHECK(Box::wrap(p.y[0], box.ly) == doctest::Approx(Box::wrap(0.05 - 0.81 * t, box.ly)).epsilon(1e-11));
    check_invariants(f, 1e-300, 0);
  }
  SUBCASE("two disks in a small thermal box") {
    const Box box{4, 4};
    auto make = [&] { return thermal_engine(box, default_spec, Scene().disk(1, 1, 0.8, 0.3).disk(3, 3, -0.5, 1.1).p); };
    auto e = make();
    const RunFigures f = watched_run(e, 50000, 10);
    f.print("two disks, thermal floor");
    const std::uint64_t contacts = e.ledger().pairs.contacts_begun;
    std::printf("two disks: %llu contacts, %llu floor hits\n", (unsigned long long)contacts,
                (unsigned long long)e.ledger().bottom_wall_hits);
    CHECK(contacts > 5);
    check_invariants(f, gas_overlap_bound(f, default_spec), gas_ledger_bound(f, default_spec, contacts, 1.0));
    check_digests("two disks", make, 20000);
  }
}

// Lx / Ly = 1000, two diameters tall: disks barely pass each other, the cell grid is one
// row of 1538 cells, and every disk is near both walls.
TEST_CASE("a box 1000 times wider than tall: lx = 2000, ly = 2") {
  const double lx = 2000, ly = 2;
  const std::size_t n = 2400;  // area fraction 0.47; more than 2048 disks with neighbors
  const std::uint64_t seed = 11, steps = 3000;
  INFO("seed " << seed);
  auto make = [&] { return thermal_engine({lx, ly}, default_spec, initial_state({n, 1.0, seed}, {lx, ly}), seed); };
  auto e = make();
  InvariantWatch<ThermalBox> watch(e, false);
  for (std::uint64_t k = 1; k <= steps; ++k) {
    e.step();
    if (k % 10 == 0) watch.check(e);
  }
  const PairAudit all = audit_all_pairs(e.particles(), e.settings().box, e.law());
  const PairAudit listed =
      audit_listed_pairs(e.particles(), e.settings().box, e.law(), e.neighbor_list());
  const RunFigures& f = watch.figures();
  f.print("lx / ly = 1000");
  const std::uint64_t contacts = e.ledger().pairs.contacts_begun;
  std::printf("lx / ly = 1000: %llu contacts, %llu floor hits, %llu lid hits\n", (unsigned long long)contacts,
              (unsigned long long)e.ledger().bottom_wall_hits, (unsigned long long)e.ledger().top_wall_hits);
  CHECK(all.contacts == listed.contacts);
  CHECK(contacts > n);
  CHECK(e.ledger().top_wall_hits > 0);
  check_invariants(f, gas_overlap_bound(f, default_spec), gas_ledger_bound(f, default_spec, contacts, 1.0));
  check_digests("lx / ly = 1000", make, 1000);
}

TEST_CASE("a box two diameters tall") {
  const Box box{20, 2};
  SUBCASE("a pair stacked from floor to lid, squeezed at 20x the thermal speed") {
    // ly - 1 = 1: the two fill the height exactly and can never part. All of the energy
    // E = v^2 can sit in their one spring: overlap sqrt(2 E / k) = 2 v t_c / pi.
    const double v = 20;
    const ContactSpec spec{1, default_tc, default_steps};
    auto e = elastic_engine(box, spec, Scene().disk(10, 0.5, 0.3, v).disk(10, 1.5, -0.3, -v).p, false);
    const RunFigures f = watched_run(e, 20000);
    f.print("stacked pair, elastic");
    const std::uint64_t contacts = e.ledger().pairs.contacts_begun;
    std::printf("stacked pair: %llu contacts, %llu + %llu wall hits, max overlap %.4f (bound %.4f)\n",
                (unsigned long long)contacts, (unsigned long long)e.ledger().bottom_wall_hits,
                (unsigned long long)e.ledger().top_wall_hits, f.max_overlap,
                energy_overlap_bound(f.initial_energy, spec, e.law()));
    CHECK(contacts > 10);
    CHECK(e.ledger().bottom_wall_hits > 10);
    // The walls' share of the ledger for pressed disks is the first-order case below; the
    // elastic walls here move no energy, and the energy stays within the contacts' walk.
    check_invariants(f, energy_overlap_bound(f.initial_energy, spec, e.law()),
                     3 * std::sqrt(double(contacts)) * kink_error(spec) * f.initial_energy);
  }
  SUBCASE("a gas at area fraction 0.6 against the thermal floor") {
    const std::size_t n = 30;
    const std::uint64_t seed = 13, steps = 20000;
    INFO("seed " << seed);
    auto make = [&] { return thermal_engine(box, default_spec, initial_state({n, 1.0, seed}, box), seed); };
    auto e = make();
    const RunFigures f = watched_run(e, steps, 10);
    f.print("two diameters tall, area fraction 0.6");
    const std::uint64_t contacts = e.ledger().pairs.contacts_begun;
    std::printf("two diameters tall: %llu contacts, %llu floor hits\n", (unsigned long long)contacts,
                (unsigned long long)e.ledger().bottom_wall_hits);
    CHECK(contacts > n);
    // Every disk here is within reach of a wall, and a disk pressed onto one by its
    // neighbors carries a first-order ledger error (the case below): measured 0.4% to 0.9%
    // of the dissipated energy over seeds 13 to 15, and up to 0.8% at t_c/dt = 40. Twice
    // the gas's 1%.
    check_invariants(f, gas_overlap_bound(f, default_spec), 2e-2 * f.dissipated);
    check_digests("two diameters tall", make, 5000);
  }
}

// ---------------------------------------------------------------- event-driven

namespace {
double ed_kinetic_energy(const Particles& p) {
  double k = 0;
  for (std::size_t i = 0; i < p.size(); ++i) k += 0.5 * (p.vx[i] * p.vx[i] + p.vy[i] * p.vy[i]);
  return k;
}
}  // namespace

// Area fraction 0.7 at restitution 0.5 with nothing heating it: the gas cools, clusters
// and, without the TC model, would collapse (infinitely many collisions in finite time).
// It must reach t_end with no overlap, its books closed, and the share of collisions the
// TC model made elastic counted (the run loop warns above 1e-3 of them).
TEST_CASE("event-driven: a dense, strongly inelastic gas finishes; the TC model's elastic share is counted") {
  const double side = 15, t_end = 500;
  const std::size_t n = 200;
  const std::uint64_t seed = 3;
  for (const bool periodic_y : {false, true}) {
    const Box box{side, side, periodic_y};
    EdSettings s;
    s.box = box;
    s.restitution = 0.5;
    s.bottom_rule = SpecularRule{};
    s.check_overlaps = true;
    const Particles initial = initial_state({n, 1.0, seed}, box);
    const double phi = M_PI / 4 * n / box.area();
    EdEngine e(s, initial);
    const double k0 = ed_kinetic_energy(e.particles());
    double px0 = 0;
    for (double v : e.particles().vx) px0 += v;
    const char* what = periodic_y ? "periodic" : "elastic walls";
    INFO(what << ", seed " << seed);
    REQUIRE_NOTHROW(e.advance_to(t_end));
    const Particles& p = e.particles();
    const Ledger& l = e.ledger();
    const double k = ed_kinetic_energy(p);
    double px = 0;
    for (double v : p.vx) px += v;
    const std::uint64_t collisions = l.pairs.contacts_begun;
    REQUIRE(collisions > 0);
    const double share = double(e.collisions_made_elastic()) / double(collisions);
    std::printf("ED %s, area fraction %.3f, alpha 0.5, TC %.0e: %llu collisions, %llu made elastic (share %.3e, %s "
                "the run loop's 1e-3), T %.3e -> %.3e, energy books off by %.1e, |dP_x| %.1e\n",
                what, phi, s.tc_time, (unsigned long long)collisions, (unsigned long long)e.collisions_made_elastic(),
                share, share > 1e-3 ? "above" : "below", k0 / n, k / n,
                std::abs(k0 - k - l.pairs.dissipated_energy) / k0, std::abs(px - px0));
    CHECK(phi == doctest::Approx(0.7).epsilon(5e-3));
    CHECK(e.time() == t_end);
    CHECK(e.collisions_made_elastic() > 0);
    CHECK(e.collisions_made_elastic() <= collisions);
    CHECK(share <= 1);
    // Cooled by two orders of magnitude: it did collapse towards rest.
    CHECK(k < 1e-2 * k0);
    CHECK(l.bottom_wall_injected == 0);
    CHECK(l.top_wall_injected == 0);
    CHECK(std::abs(k0 - k - l.pairs.dissipated_energy) < 1e-9 * k0);
    CHECK(std::abs(px - px0) < 1e-12 * n);
    for (std::size_t i = 0; i < p.size(); ++i) {
      CHECK(std::isfinite(p.vx[i]));
      CHECK(p.x[i] >= 0);
      CHECK(p.x[i] < side);
      if (!periodic_y) {
        CHECK(p.y[i] >= 0.5 - 1e-9);
        CHECK(p.y[i] <= side - 0.5 + 1e-9);
      }
    }
  }
  SUBCASE("elastic disks: the TC model counts nothing") {
    EdSettings s;
    s.box = {side, side, true};
    s.restitution = 1;
    EdEngine e(s, initial_state({n, 1.0, seed}, s.box));
    e.advance_to(20);
    CHECK(e.ledger().pairs.contacts_begun > 1000);
    CHECK(e.collisions_made_elastic() == 0);
  }
}

// ---------------------------------------------------------------- defects found by these cases

// Two disks closing head-on by more than 2 (1 - overlap_limit) = 1 per step could jump
// from one side of each other to the other between two looks of the overlap check, and
// with the default skin a relative step above 1 - limit could swap them in the very step
// the check stops. The step refuses any disk moving more than (1 - overlap_limit) / 2 in
// one step (speeds far outside a gas at T_wall = 1: 250 at the default dt), so neither can
// happen: every run below stops, with the disks still in order.
TEST_CASE("a step too long for the overlap limit stops the run before disks pass through each other") {
  const ContactSpec spec{default_restitution, 0.2, default_steps};  // dt = 0.01
  const double dt = spec.time_step();
  auto approach = [&](double skin_setting, double step_length, double gap) {
    DemSettings s = settings_for({40, 40, true}, spec);
    s.skin = skin_setting;
    const double u = step_length / dt;
    PeriodicBox e(s, law_for(spec), Scene().disk(20 - 0.5 * (1 + gap) - 3 * step_length, 20, u, 0)
                         .disk(20 + 0.5 * (1 + gap) + 3 * step_length, 20, -u, 0)
                         .p);
    bool stopped = false, order_kept = true;
    for (int k = 0; k < 12 && !stopped; ++k) {
      try {
        e.step();
      } catch (const std::runtime_error&) {
        stopped = true;
      }
      const Particles& p = e.particles();
      order_kept = order_kept && p.x[index_of(p, 1)] - p.x[index_of(p, 0)] > 0;
    }
    return std::pair{stopped, order_kept};
  };
  SUBCASE("skin 1: a pair closing by 1.98 per step") {
    int passed_unseen = 0;
    for (int g = 0; g < 20; ++g) {
      const auto [stopped, order_kept] = approach(1.0, 0.99, g * 0.099);
      passed_unseen += !stopped && !order_kept;
    }
    std::printf("skin 1, relative step 1.98: %d of 20 initial gaps passed through each other with no error\n",
                passed_unseen);
    CHECK(passed_unseen == 0);
  }
  SUBCASE("default skin 0.3: a pair closing by 0.58 per step") {
    int swapped = 0, stopped_runs = 0;
    for (int g = 0; g < 20; ++g) {
      const auto [stopped, order_kept] = approach(skin, 0.29, g * 0.029);
      swapped += !order_kept;
      stopped_runs += stopped;
    }
    std::printf("skin 0.3, relative step 0.58: %d of 20 runs stopped, %d with the disks already through each other\n",
                stopped_runs, swapped);
    CHECK(stopped_runs == 20);
    CHECK(swapped == 0);
  }
}

// DEFECT (reported, not fixed here). A disk pressed onto a wall by contact forces is put
// back across the contact plane every step or two (Wall::apply, horizontal_wall.hpp,
// resolves each crossing as a hard-disk impact), and the energy of those reflections is
// booked to first order in dt only. At the elastic floor K + U drifts by O(dt) where
// nothing should change it; at the thermal floor the booking 1/2 (out^2 - in^2) uses the
// half-step velocity, which for a pressed disk includes the contact force's kick, and it
// differs from the change of K + U by about -(dt/4) sum F_y (v_in + v_out) over the hits.
// Dilute runs are not affected (near jamming, 77 of 450 floor hits are pressed, 0.02% of
// the dissipation); a disk under a fast impact or a dense layer on the floor is.
TEST_CASE("the ledger of a disk pressed onto a wall closes to second order" * doctest::may_fail()) {
  const Box box{20, 10};
  SUBCASE("two disks sent down at v = 2 onto one on the elastic floor among two neighbors") {
    double share[3];
    const double steps_per_contact[] = {20, 40, 80};
    for (int k = 0; k < 3; ++k) {
      const ContactSpec spec{default_restitution, default_tc, steps_per_contact[k]};
      const double h = std::sqrt(3.0) / 2;
      Scene scene;
      scene.disk(10, 0.5, 0, 0).disk(9, 0.5, 0, 0).disk(11, 0.5, 0, 0);
      scene.disk(9.5, 0.5 + h, 0, -2).disk(10.5, 0.5 + h, 0, -2);
      auto e = elastic_engine(box, spec, scene.p);
      const RunFigures f = watched_run(e, static_cast<std::uint64_t>(3 / spec.time_step()), 10);
      share[k] = std::abs(f.final_ledger_mismatch) / f.dissipated;
    }
    std::printf("pressed onto the elastic floor: ledger mismatch / dissipated %.3e, %.3e, %.3e at t_c/dt = 20, 40, "
                "80 (ratios %.2f, %.2f)\n",
                share[0], share[1], share[2], share[0] / share[1], share[1] / share[2]);
    CHECK(share[0] < 2e-2);
    CHECK(share[0] / share[1] > 3);
    CHECK(share[1] / share[2] > 3);
  }
  SUBCASE("a disk at rest on the thermal floor struck from above at w = 20") {
    const double w = 20, dt = default_spec.time_step();
    auto e = thermal_engine(box, default_spec, Scene().disk(10, 0.5, 0, 0).disk(10, 1.5 + 0.37 * dt * w, 0, -w).p, 3);
    InvariantWatch<ThermalBox> watch(e);
    double predicted = 0;  // -(dt/4) sum over floor hits of F_y (v_in + v_out)
    for (int k = 0; k < 300; ++k) {
      const Particles before = e.particles();
      const std::uint64_t hits = e.ledger().bottom_wall_hits;
      e.step();
      watch.check(e);
      if (e.ledger().bottom_wall_hits == hits) continue;
      const Particles& p = e.particles();
      for (std::size_t i = 0; i < before.size(); ++i) {
        const double in = -(before.vy[i] + dt * before.fy[i]);
        const double out = p.vy[index_of(p, before.id[i])];
        if (in > 0 && out > 0 && before.y[i] - dt * in < 0.5) predicted -= 0.25 * dt * before.fy[i] * (in + out);
      }
    }
    const RunFigures& f = watch.figures();
    std::printf("pressed onto the thermal floor: %llu floor hits, injected %.4f, ledger mismatch %.4f (%.1f%% of the "
                "collision energy), -(dt/4) sum F_y (v_in + v_out) = %.4f\n",
                (unsigned long long)e.ledger().bottom_wall_hits, f.injected, f.final_ledger_mismatch,
                100 * f.final_ledger_mismatch / (0.5 * w * w), predicted);
    CHECK(std::abs(f.final_ledger_mismatch - predicted) < 0.1 * std::abs(predicted));
    CHECK(std::abs(f.final_ledger_mismatch) < 2e-2 * f.dissipated + kink_error(default_spec) * f.initial_energy);
  }
}

// x - lx floor(x / lx) rounds up to lx itself for a tiny negative x; Box::wrap returns the
// seam as 0 then, so the state never holds x == lx, outside the box [0, lx) that box.hpp
// states and build_neighbor_list requires.
TEST_CASE("after a list build every x lies in [0, lx)") {
  const Box box{20, 20, true};
  // A disk at x = 0 drifting left by 1e-23 per step, and a fast one forcing list builds.
  auto e = periodic_engine(box, default_spec, Scene().disk(0, 5, -1e-20, 0).disk(10, 15, 100, 0).p);
  e.run(10);
  const Particles& p = e.particles();
  const double x = p.x[index_of(p, 0)];
  std::printf("x = 0 drifting left: after %llu list builds x = %.17g (lx = %g)\n",
              (unsigned long long)e.ledger().neighbor_builds, x, box.lx);
  CHECK(e.ledger().neighbor_builds > 1);
  CHECK(x >= 0);
  CHECK(x < box.lx);
}
