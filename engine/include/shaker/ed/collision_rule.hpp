#pragma once
// The binary collision of two smooth inelastic hard disks of equal mass (m = 1): the
// normal relative velocity is reversed and scaled by the restitution alpha, the tangential
// one is untouched (Poschel & Schwager, Computational Granular Dynamics, eq. 3.9 with
// equal masses; docs/physics.md). A pure function: geometry and velocities in, the change of
// velocity and the energy lost out.

namespace shaker::ed {

struct CollisionOutcome {
  // Velocity change of disk i (mass 1, so also the impulse on i); disk j gets minus this.
  double dvx = 0, dvy = 0;
  // Kinetic energy lost: (1 - alpha^2) / 4 (v_ij . n)^2, i.e. (1 - alpha^2) mu v_n^2 / 2
  // with the reduced mass mu = 1/2.
  double dissipated = 0;
};

// n = (r_i - r_j) / |r_i - r_j| at contact, (vx, vy) = v_i - v_j, approach = v_ij . n < 0:
//   v_i' = v_i - (1 + alpha)/2 (v_ij . n) n,   v_j' = v_j + (1 + alpha)/2 (v_ij . n) n.
inline CollisionOutcome inelastic_collision(double nx, double ny, double normal_velocity, double restitution) {
  const double j = 0.5 * (1 + restitution) * normal_velocity;
  return {-j * nx, -j * ny, 0.25 * (1 - restitution * restitution) * normal_velocity * normal_velocity};
}

}  // namespace shaker::ed
