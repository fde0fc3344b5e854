#pragma once
// What happens to the normal velocity of a disk that reaches a wall. Rules are pure
// functions of the incoming normal speed and of the particle's (id, step) random counter.
#include <cmath>
#include <cstdint>

#include "shaker/util/counter_rng.hpp"

namespace shaker {

// Elastic reflection: v_n -> -v_n.
struct SpecularRule {
  static constexpr const char* name = "elastic";
  double outgoing_speed(double incoming, std::uint32_t, std::uint64_t) const { return incoming; }
};

// Stochastic thermal wall at temperature T: the outgoing normal speed follows the
// flux-weighted Maxwellian, P(v) = (v / T) exp(-v^2 / 2T), drawn as sqrt(-2 T ln U),
// U uniform in (0, 1]. The tangential velocity is kept (Argentina, Clerc & Soto 2002).
struct ThermalRule {
  static constexpr const char* name = "thermal";
  double temperature = 1;
  CounterRng rng;

  double outgoing_speed(double, std::uint32_t id, std::uint64_t step) const {
    return thermal_speed(temperature, rng.uniform(RandomStream::thermal_wall, id, step));
  }
  static double thermal_speed(double temperature, double u) { return std::sqrt(-2 * temperature * std::log(u)); }
};

}  // namespace shaker
