// Energy conservation of the soft-disk engine: an elastic system, periodic or with elastic
// walls, conserves energy. P_x conservation and the energy ledger, which both engines
// promise, are in engine_properties_test.
#include <doctest/doctest.h>

#include <cmath>
#include <cstdio>

#include "support/small_scenes.hpp"

using namespace shaker;
using namespace shaker::testing;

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
// `walls`: the box has its two walls (else it is periodic along y as well as x, and no
// disk may meet a wall).
template <class MakeBox>
void check_energy_walk(const char* what, bool walls, MakeBox make_box, std::uint64_t steps_at_20) {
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
  CHECK(l.pairs.contacts_begun > 0);
  CHECK(l.pairs.dissipated_energy == 0);
  if (walls) {
    // Elastic walls are met, and give and take nothing.
    CHECK(l.bottom_wall_hits > 0);
    CHECK(l.top_wall_hits > 0);
    CHECK(l.bottom_wall_injected + l.top_wall_injected == 0);
  } else {
    CHECK(l.bottom_wall_hits + l.top_wall_hits == 0);
  }
  // Stated bound at t_c / dt = 20: rms change per block (1e4 steps) below 5e-4 of E.
  CHECK(c.rms_increment < 5e-4);
  CHECK(c.rms_increment / f.rms_increment > 2.5);
  for (const EnergyError& e : {c, f}) CHECK(std::abs(e.final_change) < 3 * std::sqrt(e.blocks) * e.rms_increment);
}
}  // namespace

TEST_CASE("elastic disks in a periodic box conserve energy over 1e6 steps") {
  check_energy_walk("periodic, area fraction 0.39", false, [](double steps_per_contact) {
    return SmallScene{.n = 250, .lx = 20, .ly = 25, .restitution = 1, .steps_per_contact = steps_per_contact,
                      .calibrated = false}
        .periodic_box();
  }, 1000000);
}

// The elastic walls mirror position and velocity exactly and add nothing to the walk.
TEST_CASE("elastic disks between elastic walls conserve energy over 1e6 steps") {
  check_energy_walk("elastic walls, area fraction 0.08", true, [](double steps_per_contact) {
    return SmallScene{.n = 100, .lx = 20, .ly = 50, .restitution = 1, .steps_per_contact = steps_per_contact,
                      .calibrated = false}
        .elastic_box();
  }, 1000000);
}
