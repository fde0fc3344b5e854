#pragma once
// What happens to the normal velocity of a disk that reaches a wall. A rule is a value
// type with a pure `outgoing_speed(WallHit)`: random numbers only from CounterRng keyed
// on the hit, the time only as the hit's time, so both engines and every thread count
// get the same numbers. A new rule is one struct here (satisfying WallRule) and one entry
// in wall_rule_registry.hpp; both engines and every scene then offer it.
#include <cmath>
#include <concepts>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <string_view>

#include "shaker/util/counter_rng.hpp"

namespace shaker {

// One disk reaching one wall.
struct WallHit {
  double incoming = 0;        // normal speed towards the wall, > 0
  std::uint32_t id = 0;       // the disk's stable id
  std::uint64_t counter = 0;  // no other hit of this disk on this wall has the same: the
                              // DEM's step, the event-driven engine's count of the disk's hits
  double time = 0;            // of the impact (exact in both engines)
};

enum class WallSide { bottom, top };

// The parameters a scene can give a rule; each rule takes the ones it needs.
struct WallParameters {
  WallSide side = WallSide::bottom;
  double temperature = 1;         // thermal
  double vibration_speed = 1;     // vibrating: A w, the amplitude of the wall's velocity
  double vibration_frequency = 10;  // vibrating: w (angular, per time unit)
  std::uint64_t seed = 1;         // of counter-based draws
};

template <class R>
concept WallRule = std::copyable<R> && requires(const R rule, const WallHit& hit, const WallParameters& p) {
  { R::name } -> std::convertible_to<std::string_view>;
  { rule.outgoing_speed(hit) } -> std::same_as<double>;
  { R::from(p) } -> std::same_as<R>;
  rule.check();  // throws std::invalid_argument, naming the value, if a parameter is out of range
};

// Elastic reflection: v_n -> -v_n.
struct SpecularRule {
  static constexpr const char* name = "elastic";
  double outgoing_speed(const WallHit& hit) const { return hit.incoming; }
  static SpecularRule from(const WallParameters&) { return {}; }
  void check() const {}
};

// Stochastic thermal wall at temperature T: the outgoing normal speed follows the
// flux-weighted Maxwellian, P(v) = (v / T) exp(-v^2 / 2T), drawn as sqrt(-2 T ln U),
// U uniform in (0, 1]. The tangential velocity is kept (Argentina, Clerc & Soto 2002).
struct ThermalRule {
  static constexpr const char* name = "thermal";
  double temperature = 1;
  CounterRng rng;
  // A thermal wall on each side draws from its own stream.
  RandomStream stream = RandomStream::thermal_wall;

  double outgoing_speed(const WallHit& hit) const {
    return thermal_speed(temperature, rng.uniform(stream, hit.id, hit.counter));
  }
  static double thermal_speed(double temperature, double u) { return std::sqrt(-2 * temperature * std::log(u)); }
  static ThermalRule from(const WallParameters& p) {
    return {p.temperature, {p.seed},
            p.side == WallSide::bottom ? RandomStream::thermal_wall : RandomStream::thermal_top_wall};
  }
  void check() const {
    if (!(temperature > 0 && std::isfinite(temperature)))
      throw std::invalid_argument("wall temperature " + std::to_string(temperature) + " must be positive and finite");
  }
};

// A wall vibrating in the limit of small amplitude: it stays at its plane but moves with
// velocity V(t) = A w cos(w t) along its normal, and a disk leaves it as from a moving
// mirror, v_n' = 2 V(t) - v_n (tangential velocity kept, so horizontal momentum is
// conserved as with the thermal wall). With incoming speed u = -v_n the outgoing speed is
// u + 2 V(t).
//
// When the wall recedes at more than u / 2 (u + 2 V <= 0), the disk would still move into
// the wall after the reflection: at a finite amplitude the wall outruns it and strikes it
// again later in its cycle, at a phase the small-amplitude limit does not resolve. Such a
// disk is reflected as by the wall at its mean velocity, zero: it leaves with u, so every
// hit leaves the wall with a positive speed. This concerns only disks slower than 2 A w,
// a small share of the hits when A w is small next to the disks' thermal speed.
struct VibratingRule {
  static constexpr const char* name = "vibrating";
  double speed_amplitude = 1;  // A w
  double frequency = 10;       // w

  double wall_velocity(double t) const { return speed_amplitude * std::cos(frequency * t); }
  double outgoing_speed(const WallHit& hit) const {
    const double out = hit.incoming + 2 * wall_velocity(hit.time);
    return out > 0 ? out : hit.incoming;
  }
  static VibratingRule from(const WallParameters& p) { return {p.vibration_speed, p.vibration_frequency}; }
  void check() const {
    if (!(speed_amplitude >= 0 && std::isfinite(speed_amplitude)))
      throw std::invalid_argument("vibration speed " + std::to_string(speed_amplitude) +
                                  " must be finite and not negative");
    if (!(frequency >= 0 && std::isfinite(frequency)))
      throw std::invalid_argument("vibration frequency " + std::to_string(frequency) +
                                  " must be finite and not negative");
  }
};

static_assert(WallRule<SpecularRule> && WallRule<ThermalRule> && WallRule<VibratingRule>);

}  // namespace shaker
