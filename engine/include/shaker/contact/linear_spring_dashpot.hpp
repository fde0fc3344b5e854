#pragma once
// Normal-only linear spring-dashpot between identical disks (diameter 1, mass 1).
//
//   f = max(0, k * overlap + gamma * approach_speed)          (repulsive, never attractive)
//
// The clamp keeps the disks from pulling each other at the end of a contact; it and the
// finite time step both change the restitution from the continuous-time value, so the
// damping is calibrated against the integrator (restitution_calibration.hpp).
//
// Hard-disk matching (reach_per_speed > 0). A soft collision lasts about t_c, so the pair
// leaves on a trajectory that trails the hard disks' by a distance proportional to the
// approach speed u: soft disks act as hard disks of a smaller diameter, 1 - O(u t_c),
// which makes the driven gas hotter by an amount linear in t_c. A matched contact begins
// farther out, at the centre distance 1 + reach(u) with reach(u) = reach_per_speed u (u at
// the step the contact begins, then kept until it ends), where the scheme's outgoing
// trajectory is the hard collision's at distance 1. The spring and dashpot act on the
// overlap 1 + reach - r, so the restitution is unchanged, and a resting contact (u = 0)
// is the plain law's. reach_limit caps the reach (the neighbor list must see that far).
#include <algorithm>

#include "shaker/contact/contact_law.hpp"

namespace shaker {

// The non-conservative part of its force (ContactForce::dissipative_force) is f - k overlap:
// gamma v while the dashpot acts, and -k overlap while the clamp holds f at zero (the spring
// energy the clamp never gives back).
struct LinearSpringDashpot {
  double stiffness = 0;  // k
  double damping = 0;    // gamma, force per unit approach speed
  double reach_per_speed = 0;  // hard-disk matching: reach per unit approach speed; 0: contacts begin at r = 1
  double reach_limit = 0;      // the largest reach

  bool matches_hard_disks() const { return reach_per_speed > 0; }
  // How far beyond touching (r = 1) a contact approaching at `approach_speed` begins.
  double reach(double approach_speed) const {
    return std::min(reach_limit, reach_per_speed * std::max(0.0, approach_speed));
  }

  // Pure function of the contact geometry; `damping_scale` scales the dashpot (a matched
  // contact's, dem_engine.hpp; 1 gives the same bits as no scale).
  ContactForce evaluate(double overlap, double approach_speed, double damping_scale = 1) const {
    const double elastic = stiffness * overlap;
    const double f = std::max(0.0, elastic + damping_scale * damping * approach_speed);
    return {f, f - elastic};
  }

  double potential_energy(double overlap) const { return 0.5 * stiffness * overlap * overlap; }
};

static_assert(ContactLaw<LinearSpringDashpot>);

}  // namespace shaker
