// Conservation laws of the soft-disk engine (docs/physics.md: "total P_x is conserved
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
// Energy error of an elastic run of `steps` steps in 100 blocks: the final relative
// change and the rms relative change per block.
struct EnergyError {
  double final_change = 0;
  double rms_increment = 0;
  int blocks = 100;
};

template <class Engine>
EnergyError energy_error(Engine& box, std::uint64_t steps) {
  auto energy = [&] { return kinetic_energy(box) + box.potential_energy(); };
  EnergyError r;
  const double e0 = energy();
  double previous = e0, sum2 = 0;
  for (int b = 0; b < r.blocks; ++b) {
    box.run(steps / r.blocks);
    const double e = energy();
    sum2 += (e - previous) * (e - previous);
    previous = e;
  }
  r.final_change = (previous - e0) / e0;
  r.rms_increment = std::sqrt(sum2 / r.blocks) / e0;
  return r;
}

// gamma = 0 (the textbook law at alpha = 1, not the calibrated one, which damps the
// scheme's small average gain): velocity Verlet on a conservative force. The kink of the
// linear spring at first touch gives each collision an energy error with a random sign,
// whose size is the restitution spread over contact phases (restitution_test: 5e-4 at
// t_c / dt = 20), so the energy random-walks. The checks: the walk shrinks with dt, and
// the final change is what a zero-mean walk of the measured steps gives (no drift).
template <class MakeBox>
void check_energy_walk(const char* what, MakeBox make_box, std::uint64_t steps_at_20) {
  auto coarse = make_box(20.0);
  const EnergyError c = energy_error(coarse, steps_at_20);
  auto fine = make_box(40.0);
  const EnergyError f = energy_error(fine, 2 * steps_at_20);
  const auto& l = coarse.ledger();
  std::printf("%s: %llu collisions, %llu wall hits in %llu steps at t_c/dt = 20: final dE/E = %.2e, "
              "rms per block %.2e; at t_c/dt = 40: final %.2e, rms %.2e\n",
              what, (unsigned long long)l.pairs.contacts_begun,
              (unsigned long long)(l.bottom_wall_hits + l.top_wall_hits), (unsigned long long)steps_at_20,
              c.final_change, c.rms_increment, f.final_change, f.rms_increment);
  CHECK(l.pairs.dissipated_energy == 0);
  CHECK(l.bottom_wall_injected + l.top_wall_injected == 0);
  // Stated bound at t_c / dt = 20: rms change per block (1e4 steps) below 5e-4 of E.
  CHECK(c.rms_increment < 5e-4);
  CHECK(c.rms_increment / f.rms_increment > 2.5);
  for (const EnergyError& e : {c, f}) CHECK(std::abs(e.final_change) < 3 * std::sqrt(e.blocks) * e.rms_increment);
}
}  // namespace

TEST_CASE("elastic disks in a periodic box conserve energy over 1e6 steps") {
  check_energy_walk("periodic, area fraction 0.39", [](double steps_per_contact) {
    return SmallScene{.n = 250, .lx = 20, .ly = 25, .restitution = 1, .steps_per_contact = steps_per_contact,
                      .calibrated = false}
        .periodic_box();
  }, 1000000);
}

// The elastic walls mirror position and velocity exactly and add nothing to the walk.
TEST_CASE("elastic disks between elastic walls conserve energy over 1e6 steps") {
  check_energy_walk("elastic walls, area fraction 0.08", [](double steps_per_contact) {
    return SmallScene{.n = 100, .lx = 20, .ly = 50, .restitution = 1, .steps_per_contact = steps_per_contact,
                      .calibrated = false}
        .elastic_box();
  }, 1000000);
}

// Velocity Verlet's kinetic energy change is the trapezoidal work of the forces; the
// engine books the dashpot's share exactly (dem_engine.hpp), so what is left is the
// spring's trapezoidal error, second order in dt / t_c.
TEST_CASE("the energy ledger closes to second order: injected - dissipated = change of energy") {
  auto mismatch = [](double steps_per_contact) {
    auto box = SmallScene{.n = 400, .lx = 20, .ly = 50, .restitution = 0.9, .steps_per_contact = steps_per_contact}
                   .thermal_box();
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
