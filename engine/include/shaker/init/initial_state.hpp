#pragma once
// Initial configurations: non-overlapping disks and Maxwellian velocities, all a pure
// function of the seed.
#include <cstdint>

#include "shaker/state/box.hpp"
#include "shaker/state/particles.hpp"

namespace shaker {

struct InitialStateSpec {
  std::size_t n = 0;
  double temperature = 1;  // of the initial Maxwellian, per velocity component
  std::uint64_t seed = 1;
};

// n disks on a random subset of the sites of the widest triangular lattice that holds
// them in the box (walls at y = 0 and y = ly unless periodic), each displaced at random
// within the room its site leaves, so that no two overlap. Velocities Maxwellian with
// zero total momentum along the periodic axes. Throws std::invalid_argument if the disks do not fit.
Particles initial_state(const InitialStateSpec& spec, const Box& box);

// Largest area fraction initial_state accepts; denser states cannot be reached by
// compressing a gas of smooth disks without jamming.
inline constexpr double max_area_fraction = 0.8;

}  // namespace shaker
