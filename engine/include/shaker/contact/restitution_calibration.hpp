#pragma once
// Builds a LinearSpringDashpot whose restitution, measured in the scheme as integrated
// (velocity Verlet, damping evaluated with the half-step velocity, force clamped at zero),
// equals the requested one.
//
// Continuous-time linear spring-dashpot with reduced mass mu = 1/2 (e.g. Schafer, Dippel &
// Wolf, J. Phys. I France 6, 5 (1996)):
//   omega = pi / t_c,  beta = -ln(alpha) / t_c,  k = mu (omega^2 + beta^2),  gamma = 2 mu beta,
// which gives alpha = exp(-beta t_c) for an unclamped contact lasting exactly t_c.
// With the clamp and a finite dt the restitution differs (about 0.55 instead of 0.5). The
// calibration keeps k and finds gamma by bisection so that the binary-collision
// restitution of the discrete scheme, averaged over the phase at which the contact begins
// within a step, equals alpha. The discrete map is linear and homogeneous in the impact
// speed, so the result holds for every impact speed. alpha = 1 keeps gamma = 0: the
// scheme is then symplectic and its mean restitution is 1 within 2e-6 at t_c/dt = 10.
#include "shaker/contact/linear_spring_dashpot.hpp"

namespace shaker {

struct ContactSpec {
  double restitution = 0.96;     // alpha = 1 - 2 q
  double contact_time = 0.01;    // t_c
  double steps_per_contact = 20; // t_c / dt
  double time_step() const { return contact_time / steps_per_contact; }
};

// Restitution of the discrete scheme for one head-on binary collision.
struct PhaseStatistics {
  double mean = 0;    // over contact phases uniform in [0, 1)
  double min = 0;
  double max = 0;
  double spread() const { return max - min; }
};

// Textbook coefficients, before calibration.
LinearSpringDashpot continuous_time_law(double restitution, double contact_time);

// Outgoing / incoming normal speed of a head-on collision integrated with time step dt;
// the contact begins a fraction `phase` of a step after the last contact-free position.
double discrete_restitution(const LinearSpringDashpot& law, double dt, double phase,
                            double impact_speed = 1.0);
PhaseStatistics discrete_restitution_over_phases(const LinearSpringDashpot& law, double dt,
                                                 int phases = 1024);

// Throws std::invalid_argument with a one-line message if the spec is out of range or its
// time step is unstable for a close-packed cluster.
LinearSpringDashpot calibrated_law(const ContactSpec& spec);

// Largest |eigenvalue| of the one-step map of the unclamped scheme for a contact whose
// stiffness and damping are scaled by `cluster_factor` (3 is the highest normal mode of a
// triangular packing of disks, 6 k / m, in units of the binary k / mu).
double step_map_spectral_radius(const LinearSpringDashpot& law, double dt, double cluster_factor);

}  // namespace shaker
