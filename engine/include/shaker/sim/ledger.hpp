#pragma once
// Cumulative counters of a run since t = 0. Observers take differences over their window.
#include <cstdint>

namespace shaker {

struct PairTally {
  std::uint64_t contacts_begun = 0;
  double dissipated_energy = 0;
  double virial_xx_time_integral = 0;  // integral over time of sum_pairs x_ij F_ij,x
  double virial_yy_time_integral = 0;

  PairTally& operator+=(const PairTally& o) {
    contacts_begun += o.contacts_begun;
    dissipated_energy += o.dissipated_energy;
    virial_xx_time_integral += o.virial_xx_time_integral;
    virial_yy_time_integral += o.virial_yy_time_integral;
    return *this;
  }
};

struct Ledger {
  std::uint64_t steps = 0;
  double time = 0;
  std::uint64_t neighbor_builds = 0;
  PairTally pairs;
  std::uint64_t bottom_wall_hits = 0, top_wall_hits = 0;
  double bottom_wall_injected = 0, top_wall_injected = 0;
  // Normal momentum the walls gave the disks (incoming plus outgoing normal speed per hit):
  // over a time and the wall's length, the pressure p_yy on the wall.
  double bottom_wall_impulse = 0, top_wall_impulse = 0;
  // Work of the body force (gravity) on the disks, per unit mass: with the walls' energy
  // and the dissipated energy it closes the kinetic energy's books.
  double body_force_work = 0;
};

}  // namespace shaker
