#include "shaker/contact/restitution_calibration.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace shaker {

namespace {

// Below this many steps per contact even alpha = 1 (the softest spring, k = mu (pi/t_c)^2)
// is unstable for close-packed disks: 3 k dt^2 / mu = 3 (pi dt/t_c)^2 must stay below 4.
const double stable_steps_per_contact = M_PI * std::sqrt(close_packed_factor) / 2;

// <e^2> of the undamped scheme within this of 1 counts as elastic: the phase average is a
// sum over ~t_c/dt rounded steps, off by ~1e-14 at 1e5 steps per contact, where the true
// gain is far smaller (calibration_corners_test).
constexpr double elastic_round_off = 1e-12;

std::string format(double v, int digits = 6) { return format_significant(v, digits); }

// v > 0 rounded up to `digits` significant digits, so that a lower limit quoted in a
// message can be used as given.
double round_up(double v, int digits) {
  const double scale = std::pow(10.0, digits - 1 - std::floor(std::log10(v)));
  return std::ceil(v * scale) / scale;
}

// Largest gamma whose close-packed step map has spectral radius <= 1. With X = 3 k dt^2/mu
// and Y = 3 gamma dt/mu the map's characteristic polynomial is z^2 - (2 - X - Y) z + 1 - Y;
// Jury's conditions give |1 - Y| <= 1 and X + 2 Y <= 4, so Y <= 2 - X / 2 (the first is
// then implied). Negative when even the undamped map is unstable (X > 4).
double stable_damping_limit(double stiffness, double dt) {
  const double x = close_packed_factor * stiffness * dt * dt / pair_reduced_mass;
  return (2 - x / 2) * pair_reduced_mass / (close_packed_factor * dt);
}

double mean_square_at(double stiffness, double damping, double dt) {
  return phase_averaged_restitution({stiffness, damping}, dt).mean_square;
}

double tolerance(double restitution) { return restitution == 1 ? elastic_round_off : 0; }

// Whether calibrate finds a stable gamma for this restitution: <e^2> falls monotonically
// with gamma on [0, stable_damping_limit] (restitution_test checks it phase by phase), so
// the limit's <e^2> is the lowest reachable.
bool reachable(double restitution, double contact_time, double steps_per_contact) {
  const double dt = contact_time / steps_per_contact;
  const LinearSpringDashpot law = continuous_time_law(restitution, contact_time);
  const double limit = stable_damping_limit(law.stiffness, dt);
  if (!(limit >= 0)) return false;
  return mean_square_at(law.stiffness, limit, dt) <= restitution * restitution + tolerance(restitution);
}

// Fewest steps per contact at which anything is accepted. Just above the stability bound
// the damping it allows is too weak to undo the undamped scheme's gain (5% at 2.72 steps),
// so even alpha = 1 would heat; reachable(1) turns true at ~2.76, by bisection.
double fewest_steps_per_contact() {
  static const double fewest = [] {
    double lo = stable_steps_per_contact, hi = 3;  // lo refused, hi accepted
    for (int it = 0; it < 60; ++it) {
      const double mid = 0.5 * (lo + hi);
      (reachable(1, 1, mid) ? hi : lo) = mid;
    }
    return hi;
  }();
  return fewest;
}

void check_spec(const ContactSpec& spec) {
  check_common_spec(spec);
  if (!(spec.steps_per_contact > stable_steps_per_contact))
    throw std::invalid_argument("steps per contact " + format(spec.steps_per_contact) +
                                " gives an unstable time step for close-packed disks at any restitution "
                                "(needs at least " +
                                format(round_up(fewest_steps_per_contact(), 4)) + "); raise --steps-per-contact");
  if (!(spec.steps_per_contact >= fewest_steps_per_contact()))
    throw std::invalid_argument("steps per contact " + format(spec.steps_per_contact) +
                                " is too few at any restitution: with a time step stable for close-packed disks even "
                                "an elastic gas heats (needs at least " +
                                format(round_up(fewest_steps_per_contact(), 4)) + "); raise --steps-per-contact");
}

[[noreturn]] void refuse_unreachable(const ContactSpec& spec) {
  const double q = (1 - spec.restitution) / 2;
  const double lowest = lowest_restitution(spec.steps_per_contact);
  const double quoted = round_up(lowest, 4);
  // (1 - quoted) / 2 is at most the largest accepted q and has few digits.
  throw std::invalid_argument("--q " + format(q, 9) + " (restitution " + format(spec.restitution, 9) +
                              ") is below the lowest restitution " + format(quoted) +
                              " the scheme reaches at --steps-per-contact " + format(spec.steps_per_contact) +
                              " with a time step stable for close-packed disks; lower --q to at most " +
                              format((1 - quoted) / 2, 12) + " or raise --steps-per-contact");
}
}  // namespace

LinearSpringDashpot continuous_time_law(double restitution, double contact_time) {
  const double omega = M_PI / contact_time;
  const double beta = -std::log(restitution) / contact_time;
  return {pair_reduced_mass * (omega * omega + beta * beta), 2 * pair_reduced_mass * beta};
}

DiscreteCollision discrete_collision(const LinearSpringDashpot& law, double dt, double phase, double impact_speed) {
  // The relative coordinate of two unit-mass disks under the engine's step: combined kick
  // v += dt f / mu, drift s += dt v, force from the new gap and the half-step velocity.
  // The gap is measured from the contact distance, which the incoming disks reach at
  // t = phase dt.
  double gap = phase * impact_speed * dt;
  double w = -impact_speed;  // d(gap)/dt
  double f = 0;
  bool touched = false;
  for (long step = 1; step < 100000000L; ++step) {
    w += dt * f / pair_reduced_mass;
    gap += dt * w;
    if (gap < 0) {
      touched = true;
      f = law.evaluate(-gap, -w).normal_force;
    } else {
      f = 0;
      if (touched) {
        // From here the flight is free: gap(t) = gap + w (t - step dt), against the hard
        // collision's w (t - phase dt).
        const double trail = w * (static_cast<double>(step) - phase) * dt - gap;
        return {w / impact_speed, trail / impact_speed};
      }
    }
  }
  throw std::runtime_error("binary collision did not end: stiffness " + format(law.stiffness));
}

double discrete_restitution(const LinearSpringDashpot& law, double dt, double phase, double impact_speed) {
  return discrete_collision(law, dt, phase, impact_speed).restitution;
}

double hard_matched_reach_per_speed(const LinearSpringDashpot& law, double dt) {
  // Each collision costs ~t_c/dt steps; the reach varies little with the phase at many
  // steps per contact, so fewer samples do there.
  const double steps = M_PI / (std::sqrt(law.stiffness / pair_reduced_mass) * dt);
  const int phases = static_cast<int>(std::clamp(4e6 / std::max(steps, 1.0), 64.0, 1024.0));
  double sum = 0;
  for (int p = 0; p < phases; ++p) {
    const DiscreteCollision c = discrete_collision(law, dt, (p + 0.5) / phases);
    sum += c.lag / (1 + c.restitution);
  }
  return sum / phases;
}

PhaseStatistics discrete_restitution_over_phases(const LinearSpringDashpot& law, double dt,
                                                 int phases) {
  PhaseStatistics s{0, 0, 1e300, -1e300};
  for (int p = 0; p < phases; ++p) {
    const double e = discrete_restitution(law, dt, (p + 0.5) / phases);
    s.mean += e / phases;
    s.mean_square += e * e / phases;
    s.min = std::min(s.min, e);
    s.max = std::max(s.max, e);
  }
  return s;
}

PhaseStatistics phase_averaged_restitution(const LinearSpringDashpot& law, double dt) {
  // At unit impact speed the first overlapping position is gap (phase - 1) dt with
  // half-step velocity -1; from there, while the contact lasts and the force is not
  // clamped, the state z_j = (gap_j, w_{j-1/2}) evolves by the linear step map, so
  // z_j = u_j + phase d_j. The collision ends at the first j where either
  //   gap_j >= 0 (the disks separate), or
  //   f_j = -k gap_j - gamma w_{j-1/2} < 0 (the clamp: then w > 0, f only falls as the gap
  //   opens, and the disks fly apart at w_{j-1/2}),
  // and either way e = w_{j-1/2}: linear in the phase on the set of phases that end at j.
  // The phases still in contact after j steps are an interval (each step keeps those
  // where two linear functions have a sign), so the leavers are at most two intervals,
  // and e is integrated exactly on each. e is continuous across the pieces: a gap reaching
  // 0 from below or a force reaching 0 from above leaves w unchanged by the next step.
  const double k = law.stiffness, gamma = law.damping;
  // gamma >= 0 is what makes the clamp final (w > 0 there).
  if (!(k > 0 && gamma >= 0 && dt > 0 && std::isfinite(k) && std::isfinite(gamma) && std::isfinite(dt)))
    throw std::invalid_argument("phase_averaged_restitution needs k > 0, gamma >= 0, dt > 0: k " + format(k) +
                                ", gamma " + format(gamma) + ", dt " + format(dt));
  double ug = -dt, uw = -1, dg = dt, dw = 0;
  double lo = 0, hi = 1;  // phases still in contact
  PhaseStatistics s{0, 0, std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity()};
  auto leave = [&](double a, double b) {
    if (!(b > a)) return;
    const double ea = uw + a * dw, eb = uw + b * dw;
    s.mean += (b - a) * (ea + eb) / 2;
    s.mean_square += (b - a) * (ea * ea + ea * eb + eb * eb) / 3;
    s.min = std::min({s.min, ea, eb});
    s.max = std::max({s.max, ea, eb});
  };
  // Restricts [clo, chi] to the phases where c0 + c1 phase is negative (or, with
  // negative = false, non-negative); the boundary itself has measure zero.
  auto keep = [](double& clo, double& chi, double c0, double c1, bool negative) {
    const double s0 = negative ? c0 : -c0, s1 = negative ? c1 : -c1;  // keep s0 + s1 phase < 0
    if (s1 > 0)
      chi = std::min(chi, -s0 / s1);
    else if (s1 < 0)
      clo = std::max(clo, -s0 / s1);
    else if (!(s0 < 0))
      chi = clo;
  };
  // A contact lasts ~t_c/dt steps, and never much more: past the clamp no phase is
  // followed, and before it the stable step map brings the disks apart within a period.
  const double most_steps = 100 * M_PI / (std::sqrt(k / pair_reduced_mass) * dt) + 1000;
  for (long j = 1; lo < hi; ++j) {
    if (!(j <= most_steps))
      throw std::runtime_error("binary collision did not end within " + format(most_steps) +
                               " steps: stiffness " + format(k) + ", damping " + format(gamma) + ", dt " + format(dt));
    double clo = lo, chi = hi;
    keep(clo, chi, ug, dg, true);                                 // gap < 0
    const double fu = -k * ug - gamma * uw, fd = -k * dg - gamma * dw;
    keep(clo, chi, fu, fd, false);                                // f >= 0
    if (!(chi > clo)) {
      leave(lo, hi);
      break;
    }
    leave(lo, clo);
    leave(chi, hi);
    lo = clo;
    hi = chi;
    uw += dt * fu / pair_reduced_mass;
    dw += dt * fd / pair_reduced_mass;
    ug += dt * uw;
    dg += dt * dw;
  }
  return s;
}

double step_map_spectral_radius(const LinearSpringDashpot& law, double dt, double cluster_factor) {
  // State (gap_n, w_{n-1/2}); a_n = -(K gap_n + G w_{n-1/2}).
  const double K = cluster_factor * law.stiffness / pair_reduced_mass;
  const double G = cluster_factor * law.damping / pair_reduced_mass;
  Eigen::Matrix2d m;
  m << 1 - dt * dt * K, dt * (1 - dt * G),
       -dt * K,         1 - dt * G;
  return m.eigenvalues().cwiseAbs().maxCoeff();
}

double lowest_restitution(double steps_per_contact) {
  check_spec({1, 1, steps_per_contact});
  // Whether a restitution is reachable is monotonic in it (restitution_test checks it on
  // a grid): a lower one needs more damping and also a stiffer spring, which lowers the
  // stability limit on the damping. Bisection in log(alpha) down to 1e-130, below
  // which alpha^2 leaves the normal doubles.
  double lo = -300, hi = 0;  // log(alpha): lo refused, hi accepted
  if (reachable(std::exp(lo), 1, steps_per_contact)) return std::exp(lo);
  for (int it = 0; it < 200 && hi - lo > 1e-15 * std::max(1.0, -lo); ++it) {
    const double mid = 0.5 * (lo + hi);
    (reachable(std::exp(mid), 1, steps_per_contact) ? hi : lo) = mid;
  }
  return std::exp(hi);
}

Calibration calibrate(const ContactSpec& spec) {
  check_spec(spec);
  const double alpha = spec.restitution, target = alpha * alpha;
  const double dt = spec.time_step();
  LinearSpringDashpot law = continuous_time_law(alpha, spec.contact_time);
  const double limit = stable_damping_limit(law.stiffness, dt);
  if (!(limit >= 0)) refuse_unreachable(spec);

  // The bracket is [0, limit]. Why it ends there and not at a doubling: for
  // gamma dt / mu >= 1 the first kick alone reverses the approach, w = gamma dt / mu - 1 +
  // (1 - phase) k dt^2 / mu >= 0, after which the force f = -k gap - gamma w is negative
  // (the disks separate or the clamp holds), so every phase leaves at that w, which grows
  // with gamma: <e^2> is lowest at or before gamma dt / mu = 1 and a target below that
  // minimum can never be bracketed. Few steps per contact turn earlier (down to ~0.63 at
  // 3 to 5 steps), but always well after the stability limit there; on [0, limit] every
  // phase's e falls with gamma (restitution_test), so bisection there has exactly one root.
  const double at_zero = mean_square_at(law.stiffness, 0, dt);
  if (at_zero <= target + tolerance(alpha)) {
    law.damping = 0;  // the undamped scheme already loses at least what is asked
  } else {
    // Within the tolerance above target, bisection ends at the limit.
    if (!(mean_square_at(law.stiffness, limit, dt) <= target + tolerance(alpha))) refuse_unreachable(spec);
    double lo = 0, hi = limit;  // <e^2>(lo) > target >= <e^2>(hi)
    for (int it = 0; it < 200; ++it) {
      const double mid = 0.5 * (lo + hi);
      if (!(mid > lo && mid < hi)) break;
      (mean_square_at(law.stiffness, mid, dt) > target ? lo : hi) = mid;
    }
    const double f_lo = mean_square_at(law.stiffness, lo, dt) - target;
    const double f_hi = mean_square_at(law.stiffness, hi, dt) - target;
    law.damping = std::abs(f_lo) < std::abs(f_hi) ? lo : hi;
  }
  if (step_map_spectral_radius(law, dt, close_packed_factor) > 1 + 1e-12)
    throw std::invalid_argument("steps per contact " + format(spec.steps_per_contact) +
                                " gives an unstable time step for close-packed disks once damped; raise "
                                "--steps-per-contact");
  Calibration c;
  c.law = law;
  c.restitution = phase_averaged_restitution(law, dt);
  const double loss = 1 - target;
  c.spread_fraction = loss > 0 ? c.restitution.variance() / loss : 0;
  if (c.spread_fraction > spread_warning_fraction) {
    const double q = (1 - alpha) / 2;
    c.warning = "--q " + format(q) + " at --steps-per-contact " + format(spec.steps_per_contact) +
                ": the restitution's spread over contact phases, var(e) = " + format(c.restitution.variance(), 3) +
                ", is " + format(100 * c.spread_fraction, 3) + "% of the energy loss 1 - alpha^2 = " +
                format(loss, 3) +
                "; the loss is matched, but collisions differ by more than they dissipate and <e> = " +
                format(c.restitution.mean, 10) + " is below alpha = " + format(alpha, 10) +
                "; raise --steps-per-contact or --q";
  }
  return c;
}

LinearSpringDashpot calibrated_law(const ContactSpec& spec) { return calibrate(spec).law; }

LawCalibration<LinearSpringDashpot> LinearSpringDashpot::calibrate(const ContactSpec& spec) {
  return shaker::calibrate(spec);
}

// The linear law's calibration, and the reach at which its outgoing trajectory is the hard
// collision's, up to the fastest approach the spec names.
LawCalibration<MatchedSpringDashpot> MatchedSpringDashpot::calibrate(const ContactSpec& spec) {
  if (!(spec.matched_up_to_speed > 0 && std::isfinite(spec.matched_up_to_speed)))
    throw std::invalid_argument("hard-disk matching up to speed " + format(spec.matched_up_to_speed) +
                                " must be positive and finite");
  const Calibration linear = shaker::calibrate(spec);
  MatchedSpringDashpot law{.spring = linear.law};
  law.reach_per_speed = hard_matched_reach_per_speed(linear.law, spec.time_step());
  law.reach_limit = law.reach_per_speed * spec.matched_up_to_speed;
  return {law, linear.restitution, linear.spread_fraction, linear.warning};
}

std::optional<std::string> calibration_warning(const ContactSpec& spec) { return calibrate(spec).warning; }

}  // namespace shaker
