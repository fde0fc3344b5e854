#pragma once
// Initial configurations: non-overlapping disks and Maxwellian velocities, all a pure
// function of the seed.
#include <cstdint>

#include "shaker/state/box.hpp"
#include "shaker/state/particles.hpp"

namespace shaker {

// A planted nucleus: a band across the box, centred at x = lx / 2, where the gas starts
// at `density` times the density of the rest (a bubble to watch grow, without waiting
// for one to nucleate). Width 0: none.
struct Nucleus {
  double width = 0;
  double density = 0.3;
};

struct InitialStateSpec {
  std::size_t n = 0;
  double temperature = 1;  // of the initial Maxwellian, per velocity component
  std::uint64_t seed = 1;
  Nucleus nucleus{};
};

// n disks on a random subset of the sites of the widest triangular lattice that holds
// them in the box (walls at y = 0 and y = ly unless periodic), each displaced at random
// within the room its site leaves, so that no two overlap. With a nucleus, the widest
// lattice that holds each part's share: the band's disks and the rest's are drawn from
// their own sites, n in all. Velocities Maxwellian with zero total momentum along the
// periodic axes. Throws std::invalid_argument if the disks do not fit.
Particles initial_state(const InitialStateSpec& spec, const Box& box);

// Largest area fraction initial_state accepts; denser states cannot be reached by
// compressing a gas of smooth disks without jamming.
inline constexpr double max_area_fraction = 0.8;

}  // namespace shaker
