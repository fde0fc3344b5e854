// Physics both engines promise, one body per property over the soft-disk DEM and the
// event-driven hard-disk reference (docs/physics.md): the total horizontal momentum is
// conserved with the thermal wall on, the energy ledger closes, and the same seed gives
// bitwise the same trajectory whatever the thread limit (the event-driven engine is
// serial; a user still relies on its bits not moving with the limit). Each property runs
// at 1 thread and at several. An engine factory builds the engine of each property's scene
// and states what that engine is held to.
#include <doctest/doctest.h>
#include <tbb/global_control.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>

#include "shaker/ed/ed_engine.hpp"
#include "shaker/init/initial_state.hpp"
#include "shaker/sim/engine_interface.hpp"
#include "shaker/util/digest.hpp"
#include "support/small_scenes.hpp"

using namespace shaker;
using namespace shaker::testing;

namespace {

// The thread limits (tbb::global_control) determinism compares bits under.
constexpr int thread_limits[] = {1, 2, 3, 8};
// The momentum and ledger scenes are below the sizes where the DEM's loops go parallel
// (8192 disks: the step's sweep takes a thread per 8 tiles of 512), so every limit runs the same serial code: they run at 1
// thread and at the most of thread_limits, not at all four, to keep the suite's time.
constexpr int serial_scene_limits[] = {1, 8};

// An engine and how long a property runs it; the run must see at least this many pair
// collisions and bottom wall hits for the check to mean something.
template <class Engine>
struct Trial {
  Engine engine;
  double t_end;
  std::uint64_t min_collisions = 0;
  std::uint64_t min_wall_hits = 0;
};

// The soft-disk engine: thermal floor, elastic lid (tests/support/small_scenes.hpp), with
// the plain contact law or with hard-disk matching (up to the wall's fastest impacts).
template <bool matched>
struct DemFactoryOf {
  using Engine = ThermalBox;

  static Engine engine(SmallScene s, std::uint64_t wall_seed) {
    if (matched) s.matched_up_to_speed = 4;
    return Engine(s.settings(), s.law(), s.initial(), thermal_bottom(s.wall_temperature, wall_seed), elastic_top(s.ly));
  }
  // `steps` steps of the scene's dt.
  static double time_of(const SmallScene& s, double steps) { return steps * s.contact().time_step(); }

  // 1e5 steps. Bound: round-off of N additions of O(1) velocities.
  static Trial<Engine> momentum() {
    const SmallScene s{.n = 600, .lx = 30, .ly = 60};
    return {engine(s, s.seed), time_of(s, 1e5), 100, 100};
  }
  static constexpr double momentum_tolerance = 1e-11;

  // Velocity Verlet's kinetic energy change is the trapezoidal work of the forces; the
  // engine books the dashpot's share exactly (dem_engine.hpp), so what is left is the
  // spring's trapezoidal error, second order in dt / t_c: below 1e-2 of the dissipated
  // energy at t_c / dt = 20, and halving dt divides it (at the end of the run) by ~4, within
  // 3 and 5.5.
  // `halvings` halves dt that many times; t = 50 at any dt.
  static Trial<Engine> ledger(int halvings) {
    const SmallScene s{.n = 400, .lx = 20, .ly = 50, .restitution = 0.9, .steps_per_contact = 20.0 * (1 << halvings)};
    return {engine(s, s.seed), 50, 1000, 50};
  }
  static constexpr double ledger_tolerance = 1e-2;
  static constexpr double min_dissipated = 100;
  static constexpr double halving_ratio_min = 3, halving_ratio_max = 5.5;

  // Enough disks for many parallel blocks (grain 1024 particles; 59 tiles of 512, so the
  // sweep runs in 2, 3 and 7 chunks at 2, 3 and 8 threads): the one scene whose loops run
  // in parallel. 3000 steps.
  static Trial<Engine> determinism(std::uint64_t initial_seed, std::uint64_t wall_seed) {
    const SmallScene s{.n = 30000, .lx = 1000, .ly = 100, .restitution = 0.9, .seed = initial_seed};
    return {engine(s, wall_seed), time_of(s, 3000), 10000, 100};
  }
  static constexpr std::uint64_t seed = 7;
};
using DemFactory = DemFactoryOf<false>;
using MatchedDemFactory = DemFactoryOf<true>;

// The event-driven engine: thermal floor, elastic lid, disks from initial_state at T = 1.
struct EdFactory {
  using Engine = EdEngine;

  static Engine engine(std::size_t n, double lx, double ly, double restitution, std::uint64_t initial_seed,
                       std::uint64_t wall_seed) {
    EdSettings s;
    s.box = {lx, ly, false};
    s.restitution = restitution;
    s.bottom_rule = ThermalRule{.temperature = 1, .rng = {.seed = wall_seed}};
    s.top_rule = SpecularRule{};
    return Engine(s, initial_state({n, 1.0, initial_seed}, s.box));
  }

  // Bound: round-off, as for the DEM (collisions exchange equal and opposite impulses,
  // the walls leave v_x alone).
  static Trial<Engine> momentum() { return {engine(600, 30, 30, 0.95, seed, seed), 500, 10000, 500}; }
  static constexpr double momentum_tolerance = 1e-11;

  // Each collision books the kinetic energy it takes and each wall hit the energy it
  // gives, as computed from the velocities it sets: the ledger closes to round-off. Dense
  // and cold under the lid, so the TC model acts too.
  static Trial<Engine> ledger(int) { return {engine(200, 20, 30, 0.8, seed, seed), 500, 1000, 50}; }
  static constexpr double ledger_tolerance = 1e-11;
  static constexpr double min_dissipated = 10;

  static Trial<Engine> determinism(std::uint64_t initial_seed, std::uint64_t wall_seed) {
    return {engine(400, 20, 50, 0.9, initial_seed, wall_seed), 200, 10000, 100};
  }
  static constexpr std::uint64_t seed = 11;
};

}  // namespace

TYPE_TO_STRING(DemFactory);
TYPE_TO_STRING(MatchedDemFactory);
TYPE_TO_STRING(EdFactory);

namespace {

template <class Engine>
const char* engine_name() {
  return EventDrivenEngine<Engine> ? "ED" : "DEM";
}

// Kinetic energy, plus the springs' potential energy where there is one.
template <class Engine>
double energy(const Engine& e) {
  if constexpr (requires { e.potential_energy(); })
    return kinetic_energy(e) + e.potential_energy();
  else
    return kinetic_energy(e);
}

// What the engine counts as its work: steps or events.
template <class Engine>
std::uint64_t work(const Engine& e) {
  if constexpr (EventDrivenEngine<Engine>)
    return e.events();
  else
    return e.steps();
}

bool same_ledger(const Ledger& a, const Ledger& b) {
  return a.steps == b.steps && a.time == b.time && a.neighbor_builds == b.neighbor_builds &&
         a.pairs.contacts_begun == b.pairs.contacts_begun && a.pairs.dissipated_energy == b.pairs.dissipated_energy &&
         a.pairs.virial_xx_time_integral == b.pairs.virial_xx_time_integral &&
         a.pairs.virial_yy_time_integral == b.pairs.virial_yy_time_integral &&
         a.bottom_wall_hits == b.bottom_wall_hits && a.top_wall_hits == b.top_wall_hits &&
         a.bottom_wall_injected == b.bottom_wall_injected && a.top_wall_injected == b.top_wall_injected;
}

template <class Engine>
void check_activity(const Trial<Engine>& trial) {
  const Ledger& l = trial.engine.ledger();
  CHECK(l.pairs.contacts_begun > trial.min_collisions);
  CHECK(l.bottom_wall_hits > trial.min_wall_hits);
}

// |energy change - (injected - dissipated)| / dissipated: the largest over 20 checkpoints
// and the one at the end.
struct LedgerMismatch {
  double worst = 0, final = 0;
};

template <class Factory>
LedgerMismatch ledger_mismatch(int halvings) {
  auto trial = Factory::ledger(halvings);
  auto& e = trial.engine;
  const double e0 = energy(e);
  LedgerMismatch m;
  for (int b = 1; b <= 20; ++b) {
    e.advance_to(trial.t_end * b / 20);
    const Ledger& l = e.ledger();
    const double booked = l.bottom_wall_injected + l.top_wall_injected - l.pairs.dissipated_energy;
    m.final = std::abs(energy(e) - e0 - booked) / l.pairs.dissipated_energy;
    m.worst = std::max(m.worst, m.final);
  }
  const Ledger& l = e.ledger();
  std::printf("%s energy ledger (dt halved %d times): %llu collisions, injected %.4f, dissipated %.4f, "
              "mismatch / dissipated: worst %.3e, at the end %.3e\n",
              engine_name<decltype(trial.engine)>(), halvings, (unsigned long long)l.pairs.contacts_begun,
              l.bottom_wall_injected, l.pairs.dissipated_energy, m.worst, m.final);
  if constexpr (EventDrivenEngine<typename Factory::Engine>)
    std::printf("  of the collisions, %llu made elastic by the TC model\n",
                (unsigned long long)e.collisions_made_elastic());
  check_activity(trial);
  CHECK(l.pairs.dissipated_energy > Factory::min_dissipated);
  CHECK(l.bottom_wall_injected > 10);
  CHECK(l.top_wall_injected == 0);  // the elastic lid
  return m;
}

struct Outcome {
  std::uint64_t digest;
  Ledger ledger;
  std::uint64_t work;
};

// The state after running a determinism trial to `fraction` of its end in `calls`
// advance_to calls.
template <class Factory>
Outcome run_to(std::uint64_t initial_seed, std::uint64_t wall_seed, int calls, double fraction = 1) {
  auto trial = Factory::determinism(initial_seed, wall_seed);
  auto& e = trial.engine;
  for (int k = 1; k <= calls; ++k) e.advance_to(fraction * trial.t_end * k / calls);
  if (fraction == 1) check_activity(trial);
  return {state_digest(e.particles(), e.settings().box, e.ledger().steps), e.ledger(), work(e)};
}

}  // namespace

// Collisions conserve momentum, both walls leave v_x unchanged and x is periodic, so P_x
// moves only by round-off.
TEST_CASE_TEMPLATE("horizontal momentum is conserved to round-off with the thermal wall on", Factory, DemFactory,
                   MatchedDemFactory, EdFactory) {
  INFO("seed " << Factory::seed);
  for (const int threads : serial_scene_limits) {
    CAPTURE(threads);
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
    auto trial = Factory::momentum();
    auto& e = trial.engine;
    const double p0 = momentum_x(e);
    double worst = 0;
    for (int b = 1; b <= 50; ++b) {
      e.advance_to(trial.t_end * b / 50);
      worst = std::max(worst, std::abs(momentum_x(e) - p0));
    }
    const Ledger& l = e.ledger();
    std::printf("%s, %d threads: P_x drift %.3e up to t = %g over %llu collisions and %llu wall hits\n",
                engine_name<decltype(trial.engine)>(), threads, worst, e.time(),
                (unsigned long long)l.pairs.contacts_begun, (unsigned long long)l.bottom_wall_hits);
    check_activity(trial);
    CHECK(worst < Factory::momentum_tolerance);
  }
}

TEST_CASE_TEMPLATE("the energy ledger closes: injected - dissipated = change of energy", Factory, DemFactory,
                   MatchedDemFactory, EdFactory) {
  INFO("seed " << Factory::seed);
  for (const int threads : serial_scene_limits) {
    CAPTURE(threads);
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
    const LedgerMismatch m = ledger_mismatch<Factory>(0);
    CHECK(m.worst < Factory::ledger_tolerance);
    // A time step's error must also shrink at the order it is said to have.
    if constexpr (TimeSteppedEngine<typename Factory::Engine>) {
      const LedgerMismatch finer = ledger_mismatch<Factory>(1);
      CHECK(m.final / finer.final > Factory::halving_ratio_min);
      CHECK(m.final / finer.final < Factory::halving_ratio_max);
    }
  }
}

// Counter-based random numbers, fixed-order sums, -ffp-contract=off (ARCHITECTURE.md).
TEST_CASE_TEMPLATE("determinism: same seed, same trajectory for 1, 2, 3 and 8 threads; another seed, another one",
                   Factory, DemFactory, MatchedDemFactory, EdFactory) {
  constexpr std::uint64_t seed = Factory::seed;
  INFO("initial seed " << seed << " wall seed " << seed);
  const Outcome reference = [&] {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 1);
    return run_to<Factory>(seed, seed, 1);
  }();
  auto same = [&](const Outcome& o) {
    return o.digest == reference.digest && same_ledger(o.ledger, reference.ledger) && o.work == reference.work;
  };
  // 1 again: the same on every run.
  for (const int threads : thread_limits) {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
    const Outcome o = run_to<Factory>(seed, seed, 1);
    std::printf("%s, %d threads: digest %s after %llu collisions, %llu neighbor builds\n",
                engine_name<typename Factory::Engine>(), threads, hex_digest(o.digest).c_str(),
                (unsigned long long)o.ledger.pairs.contacts_begun, (unsigned long long)o.ledger.neighbor_builds);
    CHECK_MESSAGE(same(o), "threads " << threads);
  }
  // Under the default limit (all cores): splitting the run into many advance_to calls
  // changes nothing; another initial state or other wall draws give another trajectory
  // (a quarter of the run is enough to tell, the floor being hit many times in it).
  CHECK(same(run_to<Factory>(seed, seed, 37)));
  const std::uint64_t quarter = run_to<Factory>(seed, seed, 1, 0.25).digest;
  CHECK(run_to<Factory>(seed + 1, seed, 1, 0.25).digest != quarter);
  CHECK(run_to<Factory>(seed, seed + 1, 1, 0.25).digest != quarter);
}
