#pragma once
// Normal-only linear spring-dashpot between identical disks (diameter 1, mass 1).
//
//   f = max(0, k * overlap + gamma * approach_speed)          (repulsive, never attractive)
//
// The clamp keeps the disks from pulling each other at the end of a contact; it and the
// finite time step both change the restitution from the continuous-time value, so the
// damping is calibrated against the integrator (restitution_calibration.hpp).
#include <algorithm>

#include "shaker/contact/contact_law.hpp"

namespace shaker {

// The non-conservative part of its force (ContactForce::dissipative_force) is f - k overlap:
// gamma v while the dashpot acts, and -k overlap while the clamp holds f at zero (the spring
// energy the clamp never gives back).
struct LinearSpringDashpot {
  double stiffness = 0;  // k
  double damping = 0;    // gamma, force per unit approach speed

  // Pure function of the contact geometry.
  ContactForce evaluate(double overlap, double approach_speed) const {
    const double elastic = stiffness * overlap;
    const double f = std::max(0.0, elastic + damping * approach_speed);
    return {f, f - elastic};
  }

  double potential_energy(double overlap) const { return 0.5 * stiffness * overlap * overlap; }
};

static_assert(ContactLaw<LinearSpringDashpot>);

}  // namespace shaker
