#pragma once
// Builds a LinearSpringDashpot whose energy loss per binary collision, measured in the
// scheme as integrated (velocity Verlet, damping evaluated with the half-step velocity,
// force clamped at zero), equals that of the requested restitution alpha.
//
// Continuous-time linear spring-dashpot with reduced mass mu = 1/2 (e.g. Schafer, Dippel &
// Wolf, J. Phys. I France 6, 5 (1996)):
//   omega = pi / t_c,  beta = -ln(alpha) / t_c,  k = mu (omega^2 + beta^2),  gamma = 2 mu beta,
// which gives alpha = exp(-beta t_c) for an unclamped contact lasting exactly t_c.
// With the clamp and a finite dt the restitution differs (about 0.55 instead of 0.5), and
// it depends on the phase at which the contact begins within a step: e(phase) is
// piecewise linear in the phase, a sawtooth whose spread falls as (t_c/dt)^-3 at
// alpha = 1 (5e-4 at 20 steps per contact) and as (t_c/dt)^-1 with damping. The
// discrete map is linear and homogeneous in the impact speed, so everything below holds
// for every impact speed.
//
// What is calibrated. A collision keeps the fraction e^2 of the relative kinetic energy;
// a gas whose contacts start at uniformly random phases loses 1 - <e^2> per collision on
// average, and that, not <e>, sets the granular temperature. So the calibration keeps k
// and finds gamma such that the phase average <e^2> equals alpha^2, the average taken
// exactly over the pieces of e(phase) (phase_averaged_restitution). Matching <e> instead
// leaves 1 - <e^2> = 1 - <e>^2 - var(e) short by var(e): within 1.4e-5 of the requested
// loss at 20 steps per contact and q = 0.02, but only a tenth of it at 4 steps and
// q = 1e-4, and net heating at 10 steps and q = 1e-7. With <e^2> matched, <e> sits below
// alpha by about var(e) / (2 alpha).
//
// alpha = 1 is calibrated too: the undamped scheme is symplectic but not exactly elastic
// across the force kink at first touch, and on average gains energy at few steps per
// contact (<e> = 1.0005 at 4 steps). Where it gains, a small gamma makes <e^2> = 1; where it
// does not (from ~150 steps per contact the gain is below round-off), gamma stays 0.
//
// What is refused (std::invalid_argument, one line naming the flags to change):
// - a time step unstable for close-packed disks: the unclamped step map of the highest
//   normal mode of a triangular packing (3 times the binary k and gamma) must have
//   spectral radius <= 1, i.e. 3 k dt^2 / mu <= 4 and 3 gamma dt / mu <= 2 - 3 k dt^2 / (2 mu);
// - a restitution below the lowest one the scheme reaches with such a time step
//   (lowest_restitution): gamma is bounded by that stability limit, 3 gamma dt / mu < 2.
//   Without it the binary restitution would reach its lowest at or before
//   gamma dt / mu = 1 (beyond, the dashpot reverses the approach within one step and e
//   rises again with gamma), so no amount of damping reaches a restitution below that;
// - fewer than ~2.76 steps per contact, where even alpha = 1 is unreachable: the damping
//   the stability allows cannot undo the undamped scheme's gain, so the gas would heat;
// - more than max_steps_per_contact steps per contact.
// What is warned about (Calibration::warning, never printed here): settings whose phase
// spread is large against the energy loss, var(e) > 1% of 1 - alpha^2. The loss is matched
// there too, so the gas does not heat, but collisions differ from each other by more than
// the requested dissipation, and <e> is below alpha by about that fraction of 1 - alpha. The rule
// is a warning, not a refusal, because nothing is unphysical there: a near-elastic gas at
// a coarse step is a legitimate (if noisy) choice. Raising the steps per contact shrinks
// var(e), as (t_c/dt)^-2 with damping. At alpha = 1 there is no loss to compare with and
// no warning; the spread is in Calibration::restitution for the caller to show.
#include <optional>
#include <string>

#include "shaker/contact/contact_spec.hpp"
#include "shaker/contact/linear_spring_dashpot.hpp"
#include "shaker/contact/matched_spring_dashpot.hpp"

namespace shaker {

// Textbook coefficients, before calibration.
LinearSpringDashpot continuous_time_law(double restitution, double contact_time);

// Outgoing / incoming normal speed of a head-on collision integrated with time step dt;
// the contact begins a fraction `phase` of a step after the last contact-free position.
// Steps the collision as the engine does.
double discrete_restitution(const LinearSpringDashpot& law, double dt, double phase,
                            double impact_speed = 1.0);

// One head-on collision as discrete_restitution integrates it, with the distance by which
// the outgoing trajectory trails the hard collision's (contact at the same distance, the
// same restitution, no duration), per unit impact speed.
struct DiscreteCollision {
  double restitution = 0;
  double lag = 0;  // [time]: trailing distance / impact speed
};
DiscreteCollision discrete_collision(const LinearSpringDashpot& law, double dt, double phase,
                                     double impact_speed = 1.0);

// The reach per unit approach speed that puts the outgoing trajectory on the hard
// collision's, averaged over contact phases: a contact that begins a distance d farther
// out leaves (1 + e) d farther out, so d = lag / (1 + e), per phase (midpoint samples).
double hard_matched_reach_per_speed(const LinearSpringDashpot& law, double dt);
// Midpoint samples of discrete_restitution at `phases` phases.
PhaseStatistics discrete_restitution_over_phases(const LinearSpringDashpot& law, double dt,
                                                 int phases = 1024);
// The same statistics, exact: integrates the piecewise linear e(phase) piece by piece.
// Costs one collision's worth of steps (~t_c/dt) whatever the resolution.
PhaseStatistics phase_averaged_restitution(const LinearSpringDashpot& law, double dt);

using Calibration = LawCalibration<LinearSpringDashpot>;

// Throws std::invalid_argument with a one-line message if the spec is out of range, its
// time step is unstable for a close-packed cluster, or its restitution is unreachable.
// The linear law's calibration; spec.matched_up_to_speed is the matched law's, not read here.
Calibration calibrate(const ContactSpec& spec);
LinearSpringDashpot calibrated_law(const ContactSpec& spec);  // calibrate(spec).law
std::optional<std::string> calibration_warning(const ContactSpec& spec);  // calibrate(spec).warning

// Smallest restitution calibrate accepts at this t_c/dt (it does not depend on t_c).
// Throws std::invalid_argument if t_c/dt accepts none.
double lowest_restitution(double steps_per_contact);

// Largest |eigenvalue| of the one-step map of the unclamped scheme for a contact whose
// stiffness and damping are scaled by `cluster_factor` (3 is the highest normal mode of a
// triangular packing of disks, 6 k / m, in units of the binary k / mu).
double step_map_spectral_radius(const LinearSpringDashpot& law, double dt, double cluster_factor);

}  // namespace shaker
