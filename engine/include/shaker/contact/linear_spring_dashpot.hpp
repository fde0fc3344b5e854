#pragma once
// Normal-only linear spring-dashpot between identical disks (diameter 1, mass 1).
//
//   f = max(0, k * overlap + gamma * approach_speed)          (repulsive, never attractive)
//
// The clamp keeps the disks from pulling each other at the end of a contact; it and the
// finite time step both change the restitution from the continuous-time value, so the
// damping is calibrated against the integrator (restitution_calibration.hpp).
#include <algorithm>

namespace shaker {

// Force of one contact and the power it removes from the relative motion.
struct ContactForce {
  double normal_force;  // >= 0, along the line of centres, pushing the disks apart
  double dissipation;   // power lost: (f - k overlap) * approach_speed, >= 0 (see below)
};

struct LinearSpringDashpot {
  double stiffness = 0;  // k
  double damping = 0;    // gamma, force per unit approach speed

  // Pure function of the contact geometry. The lost power is the work of the
  // non-conservative part of the force: gamma v^2 while the dashpot acts, and while the
  // clamp holds f at zero the spring energy that the spring never gives back.
  ContactForce evaluate(double overlap, double approach_speed) const {
    const double elastic = stiffness * overlap;
    const double f = std::max(0.0, elastic + damping * approach_speed);
    return {f, (f - elastic) * approach_speed};
  }

  double potential_energy(double overlap) const { return 0.5 * stiffness * overlap * overlap; }
};

}  // namespace shaker
