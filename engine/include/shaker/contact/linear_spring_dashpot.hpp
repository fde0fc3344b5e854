#pragma once
// Normal-only linear spring-dashpot between identical disks (diameter 1, mass 1), in
// contact while they overlap (r < 1):
//
//   f = max(0, k * overlap + gamma * approach_speed)          (repulsive, never attractive)
//
// The clamp keeps the disks from pulling each other at the end of a contact; it and the
// finite time step both change the restitution from the continuous-time value, so the
// damping is calibrated against the integrator (restitution_calibration.hpp).
#include <algorithm>
#include <string_view>

#include "shaker/contact/contact_law.hpp"

namespace shaker {

// The non-conservative part of its force (ContactForce::dissipative_force) is f - k overlap:
// gamma v while the dashpot acts, and -k overlap while the clamp holds f at zero (the spring
// energy the clamp never gives back).
struct LinearSpringDashpot {
  double stiffness = 0;  // k
  double damping = 0;    // gamma, force per unit approach speed

  using History = NoHistory;
  static constexpr std::string_view name = "linear";
  static constexpr std::string_view summary = "linear spring-dashpot, in contact from touching";
  static LawCalibration<LinearSpringDashpot> calibrate(const ContactSpec& spec);  // restitution_calibration.cpp

  // The spring and dashpot at this overlap; `damping_scale` scales the dashpot (a matched
  // contact's; 1 gives the same bits as no scale).
  ContactForce evaluate(double overlap, double approach_speed, double damping_scale = 1) const {
    const double elastic = stiffness * overlap;
    const double f = std::max(0.0, elastic + damping_scale * damping * approach_speed);
    return {f, f - elastic};
  }
  double potential_energy(double overlap) const { return 0.5 * stiffness * overlap * overlap; }

  double largest_reach() const { return 0; }
  ContactForce force(double r, double approach_speed, NoHistory) const { return evaluate(1 - r, approach_speed); }
  double potential_energy(double r, NoHistory) const { return potential_energy(1 - r); }
  ContactParameters parameters() const { return {{"stiffness", stiffness}, {"damping", damping}}; }
};

}  // namespace shaker
