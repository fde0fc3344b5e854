#pragma once
// What the DEM asks of a contact law between two identical disks (diameter 1, mass 1): the
// normal force of one contact as a pure function of its geometry, and the elastic energy
// it stores. A second law is one more value type satisfying ContactLaw, with its own
// calibration (as restitution_calibration.hpp does for the linear spring-dashpot).
#include <concepts>

namespace shaker {

// Force of one contact, and its non-conservative part: the force beyond the conservative
// one. Its work is the energy the contact dissipates.
struct ContactForce {
  double normal_force;       // >= 0, along the line of centres, pushing the disks apart
  double dissipative_force;  // normal_force minus the conservative force
};

template <class L>
concept ContactLaw = std::copyable<L> && requires(const L law, double overlap, double approach_speed) {
  { law.evaluate(overlap, approach_speed) } -> std::same_as<ContactForce>;
  { law.potential_energy(overlap) } -> std::convertible_to<double>;
};

}  // namespace shaker
