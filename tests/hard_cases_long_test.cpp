// The long hard cases (label `validation`): the energy of an elastic box over 1e7 steps,
// and longer runs of the default suite's dense and strongly inelastic states
// (hard_cases_test).
#include <doctest/doctest.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "shaker/ed/ed_engine.hpp"
#include "support/dem_invariants.hpp"
#include "support/hard_scenes.hpp"
#include "support/small_scenes.hpp"

using namespace shaker;
using namespace shaker::testing;
using namespace shaker::testing::hard;

namespace {

// Energy of an elastic run sampled every `sub_block` steps, `sub_blocks` times.
struct EnergyWalk {
  double initial = 0;
  std::vector<double> energy;  // after each sub-block
};

template <class Engine>
EnergyWalk walk(Engine& box, std::uint64_t sub_block, int sub_blocks) {
  auto energy = [&] { return kinetic_energy(box) + box.potential_energy(); };
  EnergyWalk w;
  w.initial = energy();
  for (int k = 0; k < sub_blocks; ++k) {
    box.run(sub_block);
    w.energy.push_back(energy());
  }
  return w;
}

// Rms relative change over windows of `width` sub-blocks (non-overlapping).
double rms_change(const EnergyWalk& w, int width) {
  double sum2 = 0, previous = w.initial;
  int windows = 0;
  for (std::size_t k = width - 1; k < w.energy.size(); k += width) {
    sum2 += (w.energy[k] - previous) * (w.energy[k] - previous);
    previous = w.energy[k];
    ++windows;
  }
  return std::sqrt(sum2 / windows) / w.initial;
}

}  // namespace

// The textbook law at alpha = 1 (gamma = 0: velocity Verlet on a conservative force, as
// in conservation_test; the calibrated law damps the scheme's tiny average gain). Each
// collision's energy error has the random sign of its contact phase (the spring's kink at
// first touch), so the energy walks: the checks are that it walks and does not drift.
//   - Diffusive: the rms change over 1e5 steps is ~sqrt(10) times that over 1e4 steps
//     (a drift would make it 10, a bounded oscillation 1). Between 2 and 5.
//   - No drift: the final change is within 3 standard deviations of a zero-mean walk of
//     the measured increments, 3 sqrt(100) rms over blocks of 1e5 steps.
//   - Absolute: |dE/E| after 1e7 steps below 3e-2. Measured (N = 100, area fraction
//     0.08, t_c/dt = 20, seeds 7 to 9): rms 8.9e-4 to 1.1e-3 per 1e5 steps, so a walk of
//     sd ~1e-2 over the run; final changes 1.4e-3, -2.1e-2, 1.5e-2; the bound is 3 sd.
//     Per 1e5 steps, below 1.6e-3 (conservation_test's 5e-4 per 1e4 steps, grown as a
//     walk).
TEST_CASE("an elastic box keeps its energy over 1e7 steps: a zero-mean walk within a stated bound") {
  const std::uint64_t steps = 10000000, sub_block = 10000;
  const int sub_blocks = static_cast<int>(steps / sub_block), width = 10;
  for (const std::uint64_t seed : {7, 8, 9}) {
    auto box = SmallScene{.n = 100, .lx = 20, .ly = 50, .restitution = 1, .contact_time = 0.02,
                          .steps_per_contact = 20, .seed = seed, .calibrated = false}
                   .elastic_box();
    const EnergyWalk w = walk(box, sub_block, sub_blocks);
    const double final_change = (w.energy.back() - w.initial) / w.initial;
    const double rms_small = rms_change(w, 1), rms_block = rms_change(w, width);
    const int blocks = sub_blocks / width;
    const Ledger& l = box.ledger();
    INFO("seed " << seed);
    std::printf("elastic box, seed %llu: %llu steps, %llu collisions, %llu wall hits; final dE/E %.3e; rms per 1e4 "
                "steps %.3e, per 1e5 steps %.3e (ratio %.2f, sqrt(10) = 3.16 for a walk); zero-mean walk bound "
                "%.3e; absolute bound 3e-2\n",
                (unsigned long long)seed, (unsigned long long)box.steps(),
                (unsigned long long)l.pairs.contacts_begun, (unsigned long long)(l.bottom_wall_hits + l.top_wall_hits),
                final_change, rms_small, rms_block, rms_block / rms_small, 3 * std::sqrt(double(blocks)) * rms_block);
    CHECK(box.steps() == steps);
    CHECK(l.pairs.contacts_begun > 100000);
    CHECK(l.pairs.dissipated_energy == 0);
    CHECK(l.bottom_wall_injected + l.top_wall_injected == 0);
    CHECK(rms_block / rms_small > 2);
    CHECK(rms_block / rms_small < 5);
    CHECK(std::abs(final_change) < 3 * std::sqrt(double(blocks)) * rms_block);
    CHECK(rms_block < 1.6e-3);
    CHECK(std::abs(final_change) < 3e-2);
  }
}

// hard_cases_test's near-jamming case ten times longer: the thermal wall has time to heat
// the bottom layers of the pack and the contacts to settle into long-lived ones.
TEST_CASE("near jamming for 20 time units: area fraction 0.8 against the thermal wall") {
  const std::size_t n = 2750;
  const double lx = 60, ly = 45;
  const std::uint64_t seed = 3, steps = 20000;
  INFO("seed " << seed);
  auto make = [&] { return thermal_engine({lx, ly}, default_spec, initial_state({n, 1.0, seed}, {lx, ly}), seed); };
  auto e = make();
  InvariantWatch<ThermalBox> watch(e, false);
  std::uint64_t mismatched_lists = 0;
  for (std::uint64_t k = 1; k <= steps; ++k) {
    e.step();
    if (k % 10 == 0) watch.check(e);
    const Particles& p = e.particles();
    if (k % 2000 == 0) {
      const PairAudit all = audit_all_pairs(p, e.settings().box, e.law());
      const PairAudit listed = audit_listed_pairs(p, e.settings().box, e.law(), e.neighbor_list());
      mismatched_lists += all.contacts != listed.contacts || all.max_overlap != listed.max_overlap;
    }
  }
  const RunFigures& f = watch.figures();
  f.print("near jamming, 20 time units");
  const std::uint64_t contacts = e.ledger().pairs.contacts_begun;
  const double overlap_bound = 2 * gas_overlap_bound(f, default_spec);
  std::printf("near jamming, 20 time units: %llu contacts, %llu floor hits, fastest disk %.3f, max overlap %.4f "
              "(bound %.4f), ledger mismatch / dissipated %.3e\n",
              (unsigned long long)contacts, (unsigned long long)e.ledger().bottom_wall_hits, f.fastest, f.max_overlap,
              overlap_bound, f.final_ledger_mismatch / f.dissipated);
  CHECK(mismatched_lists == 0);
  CHECK(f.clamped > 0);
  check_invariants(f, overlap_bound, gas_ledger_bound(f, default_spec, contacts, 1.0));
  check_digests("near jamming, 20 time units", make, 5000);
}

// hard_cases_test's gas at the lowest restitution, run on until the thermal wall's input
// and the contacts' dissipation balance: a cold cluster under the lid fed from below.
TEST_CASE("the most inelastic grains for 100 time units: a cluster fed by the thermal wall") {
  const double alpha = lowest_restitution(default_steps);
  const ContactSpec spec{alpha, default_tc, default_steps};
  const std::size_t n = 400;
  const double lx = 20, ly = 40;
  const std::uint64_t seed = 5, steps = 100000;
  INFO("seed " << seed);
  auto make = [&] { return thermal_engine({lx, ly}, spec, initial_state({n, 1.0, seed}, {lx, ly}), seed); };
  auto e = make();
  const RunFigures f = watched_run(e, steps, 100);
  f.print("lowest restitution gas, 100 time units");
  const std::uint64_t contacts = e.ledger().pairs.contacts_begun;
  std::printf("lowest restitution gas, 100 time units: %llu contacts, %llu floor hits, injected %.3f, dissipated "
              "%.3f, ledger mismatch / dissipated %.3e\n",
              (unsigned long long)contacts, (unsigned long long)e.ledger().bottom_wall_hits, f.injected,
              f.dissipated, f.final_ledger_mismatch / f.dissipated);
  CHECK(contacts > 10 * n);
  CHECK(f.clamped > 0);
  // Cooled to a cluster whose energy is a small fraction of the initial gas's, while the
  // wall keeps feeding it.
  CHECK(f.energy < 1e-2 * f.initial_energy);
  CHECK(f.injected > 0);
  check_invariants(f, gas_overlap_bound(f, spec), gas_ledger_bound(f, spec, contacts, 1.0));
  check_digests("lowest restitution gas, 100 time units", make, 20000);
}

// hard_cases_test's event-driven collapse run four times longer, with elastic walls, where
// the cluster pressed against them makes most collisions TC-elastic.
TEST_CASE("event-driven: a dense, strongly inelastic gas between elastic walls to t = 2000") {
  const Box box{15, 15, false};
  const std::size_t n = 200;
  const std::uint64_t seed = 3;
  EdSettings s;
  s.box = box;
  s.restitution = 0.5;
  s.bottom_rule = SpecularRule{};
  s.check_overlaps = true;
  EdEngine e(s, initial_state({n, 1.0, seed}, box));
  auto energy = [&] {
    double k = 0;
    for (std::size_t i = 0; i < n; ++i)
      k += 0.5 * (e.particles().vx[i] * e.particles().vx[i] + e.particles().vy[i] * e.particles().vy[i]);
    return k;
  };
  const double k0 = energy();
  INFO("seed " << seed);
  REQUIRE_NOTHROW(e.advance_to(2000));
  const std::uint64_t collisions = e.ledger().pairs.contacts_begun;
  const double share = double(e.collisions_made_elastic()) / double(collisions);
  const double k = energy();
  std::printf("ED elastic walls to t = 2000: %llu collisions, %llu made elastic (share %.3e), %llu events, T %.3e, "
              "energy books off by %.1e\n",
              (unsigned long long)collisions, (unsigned long long)e.collisions_made_elastic(), share,
              (unsigned long long)e.events(), k / n, std::abs(k0 - k - e.ledger().pairs.dissipated_energy) / k0);
  CHECK(e.time() == 2000);
  CHECK(e.collisions_made_elastic() > 0);
  CHECK(share <= 1);
  CHECK(std::abs(k0 - k - e.ledger().pairs.dissipated_energy) < 1e-9 * k0);
}
