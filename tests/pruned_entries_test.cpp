// Pruned list entries (neighbor/pruned_entries.hpp): a step that scans only the entries within
// a shell of touching gives bitwise the trajectory of one that scans every entry. Each
// scene runs with every entry scanned, with shells narrow enough that the bound on the
// disks' moves decides a prune every few steps, and with the shell the cost model
// chooses. The narrow shells let a contact through, and change the bits, when the bound
// on the disks' moves falls short: with a prune allowed at twice the bound these tests
// fail. The bound counts the drift at the fastest speed, the next kick of a contact force
// and of gravity, and what the walls do in the step; the scenes give each a part.
#include <doctest/doctest.h>

#include <cstdio>
#include <string>

#include "shaker/effects/body_force.hpp"
#include "shaker/util/digest.hpp"
#include "support/small_scenes.hpp"

using namespace shaker;
using namespace shaker::testing;

namespace {

// A dense, hot gas: many tiles (512 disks each), fast disks off the thermal wall, and a
// packed layer under the lid where contacts last.
SmallScene dense_hot_scene() {
  SmallScene s;
  s.n = 2600;
  s.lx = 120;
  s.ly = 30;
  s.wall_temperature = 4;
  s.initial_temperature = 1;
  s.seed = 41;
  return s;
}

struct Run {
  std::uint64_t digest = 0, contacts = 0, prunes = 0, builds = 0;
};

template <class Engine>
Run finish(Engine& e, std::uint64_t steps) {
  e.run(steps);
  return {state_digest(e.particles(), e.settings().box, e.steps()), e.ledger().pairs.contacts_begun,
          e.pruned_entries().prunes(), e.ledger().neighbor_builds};
}

// The scene's thermal box at a given prune shell, run for `steps`.
auto thermal_box_runs(const SmallScene& scene, std::uint64_t steps) {
  return [scene, steps](double shell) {
    DemSettings s = scene.settings();
    s.prune_shell = shell;
    ThermalBox e(s, scene.law(), scene.initial(), thermal_bottom(scene.wall_temperature, scene.seed),
                 elastic_top(scene.ly));
    return finish(e, steps);
  };
}

// Runs make(prune_shell) at each shell and checks every run against the full scan.
template <class Make>
void check_same_bits(const char* what, const Make& make, double skin) {
  const Run full = make(0.0);
  CHECK(full.prunes == 0);
  CHECK(full.contacts > 100);
  for (const double shell : {0.02 * skin, 0.1 * skin, 0.5 * skin, -1.0}) {
    const Run pruned = make(shell);
    std::printf("%s, shell %s: digest %s (full scan %s), %llu prunes, %llu builds, %llu contacts\n", what,
                shell < 0 ? "chosen" : std::to_string(shell).c_str(), hex_digest(pruned.digest).c_str(),
                hex_digest(full.digest).c_str(), (unsigned long long)pruned.prunes, (unsigned long long)pruned.builds,
                (unsigned long long)pruned.contacts);
    INFO(what << ", shell " << shell);
    CHECK(pruned.digest == full.digest);
    CHECK(pruned.contacts == full.contacts);
    if (shell > 0) CHECK(pruned.prunes > 10 * pruned.builds);  // pruned between builds, not only at them
  }
}

}  // namespace

TEST_CASE("pruned entries: the thermal box's trajectory is the full scan's, at 1 and 2 threads") {
  const SmallScene scene = dense_hot_scene();
  for (const int threads : {1, 2}) {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
    check_same_bits(("thermal box, " + std::to_string(threads) + " threads").c_str(), thermal_box_runs(scene, 4000),
                    scene.skin);
  }
}

TEST_CASE("pruned entries: a wall far hotter than the gas, whose fresh speeds set the bound") {
  // The disks leaving the wall are ~50x faster than the gas they fly into, so the bound
  // is theirs: one left out of it would cross a narrow shell within a step or two.
  SmallScene scene = dense_hot_scene();
  scene.wall_temperature = 400;
  scene.initial_temperature = 0.01;
  scene.contact_time = 0.002;
  check_same_bits("hot wall, cold gas", thermal_box_runs(scene, 3000), scene.skin);
}

TEST_CASE("pruned entries: hard-disk matched contacts, whose reach the prune keeps") {
  SmallScene scene = dense_hot_scene();
  scene.matched_up_to_speed = 6;
  scene.contact_time = 0.04;
  scene.steps_per_contact = 10;
  check_same_bits("matched contacts", thermal_box_runs(scene, 3000), scene.skin);
}

TEST_CASE("pruned entries: tilted gravity kicks every disk, and an engine without tallies keeps no flags") {
  const SmallScene scene = dense_hot_scene();
  using Tilted = DemEngine<LinearSpringDashpot, Wall<ThermalRule>, Wall<SpecularRule>, UniformGravity, all_tallies>;
  check_same_bits("tilted gravity",
                  [&](double shell) {
                    DemSettings s = scene.settings();
                    s.prune_shell = shell;
                    Tilted e(s, scene.law(), scene.initial(), thermal_bottom(scene.wall_temperature, scene.seed),
                             elastic_top(scene.ly), UniformGravity{0.3, -2.0});
                    return finish(e, 4000);
                  },
                  scene.skin);
  // Without pair tallies the touching flags are scratch, rewritten by each scan: pruning
  // must clear the entries it leaves out. The contacts are not counted there, so the
  // digest alone is compared.
  using Bare = DemEngine<LinearSpringDashpot, Wall<ThermalRule>, Wall<SpecularRule>, NoBodyForce, PairNeeds{}>;
  auto bare = [&](double shell) {
    DemSettings s = scene.settings();
    s.prune_shell = shell;
    Bare e(s, scene.law(), scene.initial(), thermal_bottom(scene.wall_temperature, scene.seed), elastic_top(scene.ly));
    return finish(e, 4000);
  };
  const Run full = bare(0.0), pruned = bare(0.02 * scene.skin);
  CHECK(pruned.prunes > 10 * pruned.builds);
  CHECK(pruned.digest == full.digest);
}
