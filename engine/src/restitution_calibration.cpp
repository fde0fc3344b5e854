#include "shaker/contact/restitution_calibration.hpp"

#include <Eigen/Dense>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace shaker {

namespace {
constexpr double reduced_mass = 0.5;
constexpr double close_packed_factor = 3.0;
constexpr int calibration_phases = 1024;

std::string format(double v) {
  std::ostringstream s;
  s.precision(6);
  s << v;
  return s.str();
}
}  // namespace

LinearSpringDashpot continuous_time_law(double restitution, double contact_time) {
  const double omega = M_PI / contact_time;
  const double beta = -std::log(restitution) / contact_time;
  return {reduced_mass * (omega * omega + beta * beta), 2 * reduced_mass * beta};
}

double discrete_restitution(const LinearSpringDashpot& law, double dt, double phase,
                            double impact_speed) {
  // The relative coordinate of two unit-mass disks under the engine's step: combined kick
  // v += dt f / mu, drift s += dt v, force from the new gap and the half-step velocity.
  double gap = phase * impact_speed * dt;
  double w = -impact_speed;  // d(gap)/dt
  double f = 0;
  bool touched = false;
  for (long step = 0; step < 100000000L; ++step) {
    w += dt * f / reduced_mass;
    gap += dt * w;
    if (gap < 0) {
      touched = true;
      f = law.evaluate(-gap, -w).normal_force;
    } else {
      f = 0;
      if (touched) return w / impact_speed;
    }
  }
  throw std::runtime_error("binary collision did not end: stiffness " + format(law.stiffness));
}

PhaseStatistics discrete_restitution_over_phases(const LinearSpringDashpot& law, double dt,
                                                 int phases) {
  PhaseStatistics s{0, 1e300, -1e300};
  for (int p = 0; p < phases; ++p) {
    const double e = discrete_restitution(law, dt, (p + 0.5) / phases);
    s.mean += e / phases;
    s.min = std::min(s.min, e);
    s.max = std::max(s.max, e);
  }
  return s;
}

double step_map_spectral_radius(const LinearSpringDashpot& law, double dt, double cluster_factor) {
  // State (gap_n, w_{n-1/2}); a_n = -(K gap_n + G w_{n-1/2}).
  const double K = cluster_factor * law.stiffness / reduced_mass;
  const double G = cluster_factor * law.damping / reduced_mass;
  Eigen::Matrix2d m;
  m << 1 - dt * dt * K, dt * (1 - dt * G),
       -dt * K,         1 - dt * G;
  return m.eigenvalues().cwiseAbs().maxCoeff();
}

LinearSpringDashpot calibrated_law(const ContactSpec& spec) {
  if (!(spec.restitution > 0 && spec.restitution <= 1))
    throw std::invalid_argument("restitution " + format(spec.restitution) + " outside (0, 1]");
  if (!(spec.contact_time > 0))
    throw std::invalid_argument("contact time " + format(spec.contact_time) + " must be positive");
  if (!(spec.steps_per_contact > 0))
    throw std::invalid_argument("steps per contact " + format(spec.steps_per_contact) + " must be positive");

  const double dt = spec.time_step();
  LinearSpringDashpot law = continuous_time_law(spec.restitution, spec.contact_time);
  if (step_map_spectral_radius(law, dt, close_packed_factor) > 1 + 1e-12)
    throw std::invalid_argument("steps per contact " + format(spec.steps_per_contact) +
                                " gives an unstable time step for close-packed disks (needs >= 3)");
  if (spec.restitution == 1) return law;  // gamma = 0: conservative, see header

  // Restitution falls monotonically with gamma; bracket then bisect.
  auto mean_at = [&](double gamma) {
    LinearSpringDashpot trial{law.stiffness, gamma};
    return discrete_restitution_over_phases(trial, dt, calibration_phases).mean;
  };
  double lo = 0, hi = law.damping;
  while (mean_at(hi) > spec.restitution) hi *= 2;
  for (int it = 0; it < 60 && hi - lo > 1e-14 * hi; ++it) {
    const double mid = 0.5 * (lo + hi);
    (mean_at(mid) > spec.restitution ? lo : hi) = mid;
  }
  law.damping = 0.5 * (lo + hi);
  if (step_map_spectral_radius(law, dt, close_packed_factor) > 1 + 1e-12)
    throw std::invalid_argument("steps per contact " + format(spec.steps_per_contact) +
                                " gives an unstable time step once damped");
  return law;
}

}  // namespace shaker
