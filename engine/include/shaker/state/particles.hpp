#pragma once
// Particle state as structure of arrays. Disks are identical (diameter 1, mass 1: the
// units of the model), so the state holds only what frictionless disks need: no radius,
// mass, spin or contact history arrays.
#include <cstdint>
#include <vector>

namespace shaker {

struct Particles {
  // Positions, and velocities at half steps (v(t + dt/2), as velocity Verlet keeps them).
  std::vector<double> x, y, vx, vy;
  // Contact forces at the current positions.
  std::vector<double> fx, fy;
  // Stable particle identity; survives reordering. Keys the random numbers of particle i.
  std::vector<std::uint32_t> id;

  std::size_t size() const { return x.size(); }

  void resize(std::size_t n) {
    for (auto* a : {&x, &y, &vx, &vy, &fx, &fy}) a->assign(n, 0.0);
    id.resize(n);
    for (std::size_t i = 0; i < n; ++i) id[i] = static_cast<std::uint32_t>(i);
  }

  // Reorders every array so that new index i holds old particle new_to_old[i].
  void permute(const std::vector<std::uint32_t>& new_to_old);
};

}  // namespace shaker
