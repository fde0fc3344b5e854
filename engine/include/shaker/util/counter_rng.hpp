#pragma once
// Counter-based random numbers (Philox 2x64-10, Salmon et al., SC'11): a number is a pure
// function of (seed, stream, particle id, counter), so it does not depend on which thread
// draws it or in what order, and no generator state has to be stored or checkpointed.
#include <array>
#include <cstdint>

#include <Random123/philox.h>
#include <Random123/uniform.hpp>

namespace shaker {

// Separate streams so that different uses of randomness never share numbers.
enum class RandomStream : std::uint32_t {
  initial_positions = 1,
  initial_velocities = 2,
  thermal_wall = 3,  // the bottom wall
  thermal_top_wall = 4,
  normal_form_noise = 5,  // initial noise of the normal form (continuum/normal_form_initial.hpp)
};

struct CounterRng {
  std::uint64_t seed = 0;

  // Two uniform numbers in (0, 1].
  std::array<double, 2> uniform_pair(RandomStream stream, std::uint32_t id, std::uint64_t counter) const {
    using Philox = r123::Philox2x64;
    const Philox::key_type key = {{seed}};
    const Philox::ctr_type ctr = {{counter, (static_cast<std::uint64_t>(stream) << 32) | id}};
    const Philox::ctr_type r = Philox()(ctr, key);
    return {r123::u01<double>(r[0]), r123::u01<double>(r[1])};
  }
  double uniform(RandomStream stream, std::uint32_t id, std::uint64_t counter) const {
    return uniform_pair(stream, id, counter)[0];
  }
};

}  // namespace shaker
