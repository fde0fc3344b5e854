// Conservation laws of the soft-disk engine (physics.md: "total P_x is conserved
// exactly"; an elastic system with elastic walls conserves energy).
#include <doctest/doctest.h>

#include <cmath>
#include <cstdio>

#include "support/small_scenes.hpp"

using namespace shaker;
using namespace shaker::testing;

TEST_CASE("horizontal momentum is conserved to round-off with the thermal wall on") {
  SmallScene scene;
  scene.n = 600;
  scene.lx = 30;
  scene.ly = 60;
  auto box = scene.thermal_box();
  const double p0 = momentum_x(box);
  INFO("seed " << scene.seed);
  double worst = 0;
  for (int block = 0; block < 50; ++block) {
    box.run(2000);
    worst = std::max(worst, std::abs(momentum_x(box) - p0));
  }
  std::printf("P_x drift over %llu steps with %llu wall hits and %llu collisions: %.3e\n",
              (unsigned long long)box.steps(), (unsigned long long)box.ledger().bottom_wall_hits,
              (unsigned long long)box.ledger().pairs.contacts_begun, worst);
  CHECK(box.ledger().bottom_wall_hits > 100);
  CHECK(box.ledger().pairs.contacts_begun > 100);
  // Round-off of N additions of O(1) velocities.
  CHECK(worst < 1e-11);
}

namespace {
// Runs `steps` steps in blocks and returns max |E - E0| / E0 and the drift between the
// mean energies of the first and last tenth of the run.
template <class Engine>
std::pair<double, double> energy_error(Engine& box, std::uint64_t steps) {
  auto energy = [&] { return kinetic_energy(box) + box.potential_energy(); };
  const double e0 = energy();
  const int blocks = 100;
  double first = 0, last = 0, worst = 0;
  for (int b = 0; b < blocks; ++b) {
    box.run(steps / blocks);
    const double e = energy();
    worst = std::max(worst, std::abs(e - e0) / e0);
    if (b < blocks / 10) first += e / (blocks / 10);
    if (b >= blocks - blocks / 10) last += e / (blocks / 10);
  }
  return {worst, std::abs(last - first) / e0};
}
}  // namespace

// alpha = 1 gives gamma = 0: velocity Verlet on a conservative force. The kink of the
// linear spring at first touch gives each collision an energy error of order
// (dt / t_c)^2 of the pair's energy with a random sign (the restitution spread of
// restitution_test), so the energy random-walks without a systematic drift.
TEST_CASE("elastic disks in a periodic box conserve energy over 1e6 steps") {
  SmallScene scene;
  scene.n = 250;
  scene.lx = 20;
  scene.ly = 25;  // area fraction 0.39: ~ 2e5 collisions in 1e6 steps
  scene.restitution = 1;
  auto box = scene.periodic_box();
  const auto [worst, drift] = energy_error(box, 1000000);
  std::printf("periodic, t_c/dt = 20, %llu collisions in 1e6 steps: max |dE|/E = %.3e, drift = %.3e\n",
              (unsigned long long)box.ledger().pairs.contacts_begun, worst, drift);
  CHECK(box.ledger().pairs.contacts_begun > 100000);
  CHECK(box.ledger().pairs.dissipated_energy == 0);
  // Stated bound over 1e6 steps (2e5 collisions) at t_c / dt = 20: 2e-3 of E.
  CHECK(worst < 2e-3);
  CHECK(drift < 2e-3);
}

// The elastic walls mirror position and velocity exactly: a dilute gas between them (few
// disks in contact while they reach a wall) keeps its energy.
TEST_CASE("elastic disks between elastic walls conserve energy over 1e6 steps") {
  SmallScene scene;
  scene.n = 100;
  scene.lx = 20;
  scene.ly = 50;  // area fraction 0.08
  scene.restitution = 1;
  auto box = scene.elastic_box();
  const auto [worst, drift] = energy_error(box, 1000000);
  const auto& l = box.ledger();
  std::printf("walls, t_c/dt = 20, %llu collisions, %llu wall hits in 1e6 steps: max |dE|/E = %.3e, drift = %.3e\n",
              (unsigned long long)l.pairs.contacts_begun, (unsigned long long)(l.bottom_wall_hits + l.top_wall_hits),
              worst, drift);
  CHECK(l.bottom_wall_hits + l.top_wall_hits > 500);
  CHECK(l.bottom_wall_injected + l.top_wall_injected == 0);
  // Stated bound over 1e6 steps: 2e-3 of E (as in the periodic box: the walls add none).
  CHECK(worst < 2e-3);
  CHECK(drift < 2e-3);
}

// Velocity Verlet's kinetic energy change is the trapezoidal work of the forces; the
// engine books the dashpot's share exactly (dem_engine.hpp), so what is left is the
// spring's trapezoidal error, second order in dt / t_c.
TEST_CASE("the energy ledger closes to second order: injected - dissipated = change of energy") {
  auto mismatch = [](double steps_per_contact) {
    SmallScene scene;
    scene.n = 400;
    scene.lx = 20;
    scene.ly = 50;
    scene.restitution = 0.9;
    scene.steps_per_contact = steps_per_contact;
    auto box = scene.thermal_box();
    auto energy = [&] { return kinetic_energy(box) + box.potential_energy(); };
    const double e0 = energy();
    box.run(static_cast<std::uint64_t>(5000 * steps_per_contact));  // t = 5
    const auto& l = box.ledger();
    const double change = energy() - e0;
    const double booked = l.bottom_wall_injected + l.top_wall_injected - l.pairs.dissipated_energy;
    std::printf("t_c/dt = %g: energy change %.4f, injected %.4f, dissipated %.4f, mismatch %.3e\n", steps_per_contact,
                change, l.bottom_wall_injected, l.pairs.dissipated_energy, change - booked);
    CHECK(l.pairs.dissipated_energy > 100);
    return std::abs(change - booked) / l.pairs.dissipated_energy;
  };
  const double coarse = mismatch(20), fine = mismatch(40);
  CHECK(coarse < 1e-2);
  // Halving dt divides the mismatch by ~4.
  CHECK(coarse / fine > 3);
  CHECK(coarse / fine < 5.5);
}
