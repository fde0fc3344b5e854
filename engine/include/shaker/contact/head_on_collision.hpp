#pragma once
// One head-on binary collision of two disks (mass 1 each, reduced mass 1/2) stepped as the
// engine steps it, for any law whose contacts begin at touching: the relative coordinate
// under the combined kick v += dt f / mu and drift gap += dt v, the force evaluated from
// the new gap (r = 1 + gap while gap < 0) and the half-step velocity (approach speed -v),
// with a fresh History. The contact begins a fraction `phase` of a step after the last
// contact-free position, so that averaging over phases uniform in [0, 1) is averaging over
// the moments at which a gas's contacts begin within a step.
//
// This is what a law's calibration measures: the restitution the scheme as integrated
// gives, not the continuous-time one (the two differ by the clamp's and the finite step's
// effect, and the scheme's depends on the phase).
#include <algorithm>
#include <limits>
#include <stdexcept>
#include <string>

#include "shaker/contact/contact_law.hpp"
#include "shaker/contact/contact_spec.hpp"

namespace shaker {

// Outgoing / incoming normal speed, and the distance by which the outgoing trajectory
// trails the hard collision's (contact at the same distance, the same restitution, no
// duration), per unit impact speed.
struct HeadOnCollision {
  double restitution = 0;
  double lag = 0;          // [time]: trailing distance / impact speed
  long contact_steps = 0;  // positions inside contact (gap < 0): the contact's duration in steps
};

template <class Law>
HeadOnCollision head_on_collision(const Law& law, double dt, double phase, double impact_speed) {
  // A contact ends: its force is >= 0, so w only grows while it lasts, and once w > 0 the
  // gap opens by at least dt w a step. The bound is for a law that breaks that.
  constexpr long most_steps = 100000000L;
  double gap = phase * impact_speed * dt;
  double w = -impact_speed;  // d(gap)/dt
  double f = 0;
  long inside = 0;
  for (long step = 1; step < most_steps; ++step) {
    w += dt * f / pair_reduced_mass;
    gap += dt * w;
    if (gap < 0) {
      ++inside;
      f = law.force(1 + gap, -w, typename Law::History{}).normal_force;
    } else {
      f = 0;
      if (inside > 0) {
        // From here the flight is free: gap(t) = gap + w (t - step dt), against the hard
        // collision's w (t - phase dt).
        const double trail = w * (static_cast<double>(step) - phase) * dt - gap;
        return {w / impact_speed, trail / impact_speed, inside};
      }
    }
  }
  throw std::runtime_error("head-on collision of the '" + std::string(Law::name) + "' law did not end within " +
                           std::to_string(most_steps) + " steps");
}

// Midpoint samples of head_on_collision's restitution at `phases` phases in [0, 1).
template <class Law>
PhaseStatistics restitution_over_phases(const Law& law, double dt, double impact_speed, int phases) {
  if (!(phases > 0)) throw std::invalid_argument("restitution_over_phases needs phases > 0: " + std::to_string(phases));
  double sum = 0, sum_square = 0;
  PhaseStatistics s{0, 0, std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity()};
  for (int p = 0; p < phases; ++p) {
    const double e = head_on_collision(law, dt, (p + 0.5) / phases, impact_speed).restitution;
    sum += e;
    sum_square += e * e;
    s.min = std::min(s.min, e);
    s.max = std::max(s.max, e);
  }
  s.mean = sum / phases;
  s.mean_square = sum_square / phases;
  return s;
}

}  // namespace shaker
