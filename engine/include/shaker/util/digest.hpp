#pragma once
// A hash of the particle state in id order (positions wrapped into the box, half-step
// velocities, step count): equal for equal trajectories, whatever the memory order.
#include <cstdint>
#include <string>

#include "shaker/state/box.hpp"
#include "shaker/state/particles.hpp"

namespace shaker {

std::uint64_t state_digest(const Particles& p, const Box& box, std::uint64_t steps);
std::string hex_digest(std::uint64_t digest);

}  // namespace shaker
