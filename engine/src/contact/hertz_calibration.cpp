// The Hertzian spring-dashpot's calibration (hertz_spring_dashpot.hpp): k from the contact
// time at the thermal speed, gamma from the phase-averaged <e^2> of the scheme as
// integrated (head_on_collision.hpp), and the refusals.
//
// Everything here depends on the spec only through t_c/dt (and alpha): in units of the
// elastic collision's deepest overlap and duration at speed_scale, the stiffness is a
// number, the time step is hertz_collision_duration / (t_c/dt), and gamma a dimensionless
// damping. So the stability bound and the lowest restitution are functions of t_c/dt
// alone, computed at the spec's default t_c and speed_scale = 1.
#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>

#include "shaker/contact/head_on_collision.hpp"
#include "shaker/contact/hertz_spring_dashpot.hpp"

namespace shaker {

namespace {

// <e^2> within this of 1 counts as elastic at alpha = 1: the undamped scheme's gain falls
// steeply with t_c/dt (2.6e-6 at 20 steps, 3.5e-9 at 100, 2.3e-13 at 1000, so no damping
// from ~600 on), and a sum of a few thousand squares is good to ~1e-15, so this separates
// a real gain from round-off.
constexpr double elastic_round_off = 1e-12;

std::string format(double v, int digits = 6) { return format_significant(v, digits); }

// v > 0 rounded up (or down) to `digits` significant digits, so that a limit quoted in a
// message can be used as given.
double round_to(double v, int digits, bool up) {
  const double scale = std::pow(10.0, digits - 1 - std::floor(std::log10(v)));
  return (up ? std::ceil(v * scale) : std::floor(v * scale)) / scale;
}

double tolerance(double restitution) { return restitution == 1 ? elastic_round_off : 0; }

// Elastic deepest overlap at impact speed v: (1/2) mu v^2 = (2/5) k d^{5/2}.
double deepest_overlap(double stiffness, double impact_speed) {
  return std::pow(5 * pair_reduced_mass * impact_speed * impact_speed / (4 * stiffness), 0.4);
}

// The step map of a close-packed cluster at the deepest overlap d of a collision at
// hertz_fastest_impact speed_scale, linearised there: stiffness dF/dd = 1.5 k d^{1/2},
// damping gamma d^{1/4}, both times close_packed_factor (the highest normal mode of a
// triangular packing). With X = 3 k_eff dt^2 / mu and Y = 3 gamma_eff dt / mu the map is
// stable for X <= 4 and Y <= 2 - X / 2 (Jury's conditions, as for the linear law).
double close_packed_x(double stiffness, double dt, double speed_scale) {
  const double d = deepest_overlap(stiffness, hertz_fastest_impact * speed_scale);
  return close_packed_factor * 1.5 * stiffness * std::sqrt(d) * dt * dt / pair_reduced_mass;
}

// Largest gamma the cluster's step map allows; negative where even the undamped map is
// unstable (X > 4).
double stable_damping_limit(double stiffness, double dt, double speed_scale) {
  const double d = deepest_overlap(stiffness, hertz_fastest_impact * speed_scale);
  const double x = close_packed_x(stiffness, dt, speed_scale);
  return (2 - x / 2) * pair_reduced_mass / (close_packed_factor * dt * std::sqrt(std::sqrt(d)));
}

// The dashpot in units of the elastic collision at speed_scale: beta = gamma v / (k d^{5/4}),
// d the deepest overlap there. In continuous time ln e is about -1.5 beta for e >= 0.6
// (beta = 0.026 at e = 0.96, 0.36 at 0.6).
double damping_scale(double stiffness, double speed_scale) {
  const double d = deepest_overlap(stiffness, speed_scale);
  return stiffness * d * std::sqrt(std::sqrt(d)) / speed_scale;
}

// One spec's head-on collisions at speed_scale, as the calibration steps them.
struct Scheme {
  double stiffness, dt, speed_scale, limit;
  int phases;
  explicit Scheme(const ContactSpec& spec)
      : stiffness(hertz_stiffness(spec.contact_time, spec.speed_scale)),
        dt(spec.time_step()),
        speed_scale(spec.speed_scale),
        // >= 0 from the fewest steps per contact on (clamped against round-off there).
        limit(std::max(0.0, stable_damping_limit(stiffness, dt, speed_scale))),
        phases(hertz_phase_count(spec.steps_per_contact)) {}
  PhaseStatistics at(double damping) const {
    return restitution_over_phases(HertzSpringDashpot{stiffness, damping}, dt, speed_scale, phases);
  }

  // A bracket of the damping whose <e^2> is `target`: the first gamma of a doubling
  // sequence, capped at the limit, whose <e^2> is at most target + tol, and the one before
  // it (or 0, whose statistics the caller gives). The sequence starts at twice the
  // continuous-time estimate (at least beta = 0.01), so that it usually takes one step.
  // Doubling, not [0, limit] at once: past ~100 steps per contact the limit's dashpot
  // holds the disks for many t_c (they separate only as fast as the spring balances the
  // dashpot, e ~ beta^-2 over a duration ~ beta^(6/5)), and a step costs the same in
  // each. nullopt if even the limit's <e^2> is above target + tol.
  struct Bracket {
    double lo, hi;
    PhaseStatistics at_lo, at_hi;  // at_lo.mean_square > target >= at_hi.mean_square - tol
  };
  std::optional<Bracket> bracket(double target, double tol, const PhaseStatistics& at_zero) const {
    const double guess = std::max(0.01, -std::log(std::sqrt(target)) / 1.5);
    Bracket b{0, std::min(limit, 2 * guess * damping_scale(stiffness, speed_scale)), at_zero, {}};
    for (;;) {
      b.at_hi = at(b.hi);
      if (b.at_hi.mean_square - target <= tol) return b;
      if (b.hi >= limit) return std::nullopt;
      b.lo = b.hi;
      b.at_lo = b.at_hi;
      b.hi = std::min(limit, 2 * b.hi);
    }
  }
};

[[noreturn]] void refuse_unreachable(const ContactSpec& spec) {
  const double q = (1 - spec.restitution) / 2;
  const double lowest = hertz_lowest_restitution(spec.steps_per_contact);
  if (lowest == hertz_lowest_accepted_restitution)
    throw std::invalid_argument("--q " + format(q, 9) + " (restitution " + format(spec.restitution, 9) +
                                ") is below " + format(lowest) +
                                ", the lowest restitution the Hertz law accepts (below it the dashpot holds the disks "
                                "together for several t_c); lower --q to at most " +
                                format((1 - lowest) / 2, 12));
  const double quoted = round_to(lowest, 4, true);
  // (1 - quoted) / 2 is at most the largest accepted q and has few digits.
  throw std::invalid_argument("--q " + format(q, 9) + " (restitution " + format(spec.restitution, 9) +
                              ") is below the lowest restitution " + format(quoted) +
                              " the Hertz scheme reaches at --steps-per-contact " + format(spec.steps_per_contact) +
                              " with a time step stable for close-packed disks; lower --q to at most " +
                              format((1 - quoted) / 2, 12) + " or raise --steps-per-contact");
}

void check_spec(const ContactSpec& spec) {
  check_common_spec(spec);
  if (!(spec.speed_scale > 0 && std::isfinite(spec.speed_scale)))
    throw std::invalid_argument("speed scale " + format(spec.speed_scale) +
                                " (the thermal speed at which the Hertz contact lasts --tc) must be positive and finite");
  // The elastic collision at the fastest impacts would bring the centres together (r = 0,
  // no line of centres): the law means nothing there.
  const double deepest = deepest_overlap(hertz_stiffness(spec.contact_time, spec.speed_scale),
                                         hertz_fastest_impact * spec.speed_scale);
  if (!(deepest < 1))
    throw std::invalid_argument("--tc " + format(spec.contact_time) + " at speed scale " + format(spec.speed_scale) +
                                " gives a Hertz overlap of " + format(deepest) + " diameters at " +
                                format(hertz_fastest_impact) + " times the speed scale (the centres would cross); "
                                "lower --tc below " +
                                format(round_to(spec.contact_time / deepest, 4, false)));
  // X <= 4 (the undamped cluster's map stable) at the deepest overlap; X scales as
  // (t_c/dt)^-2, so this is a bound on t_c/dt alone.
  if (!(spec.steps_per_contact >= hertz_fewest_steps_per_contact()))
    throw std::invalid_argument("steps per contact " + format(spec.steps_per_contact) +
                                " gives an unstable time step for close-packed disks at the deepest Hertz overlap (of "
                                "a head-on collision at " +
                                format(hertz_fastest_impact) + " times the thermal speed) at any restitution (needs at "
                                "least " +
                                format(round_to(hertz_fewest_steps_per_contact(), 4, true)) +
                                "); raise --steps-per-contact");
}
}  // namespace

double hertz_contact_time(double stiffness, double impact_speed) {
  return hertz_collision_duration * deepest_overlap(stiffness, impact_speed) / impact_speed;
}

double hertz_stiffness(double contact_time, double speed_scale) {
  // t_c = C d / v with d = (5 mu v^2 / (4 k))^{2/5}: d = t_c v / C, k = 5 mu v^2 / (4 d^{5/2}).
  const double d = contact_time * speed_scale / hertz_collision_duration;
  return 5 * pair_reduced_mass * speed_scale * speed_scale / (4 * d * d * std::sqrt(d));
}

int hertz_phase_count(double steps_per_contact) {
  // The midpoint rule's error comes mostly from a cusp: as the phase approaches 1 the
  // first position inside contact has an overlap d -> 0, and its dashpot gamma d^{1/4}
  // makes e(phase) go as (1 - phase)^{1/4} there; elsewhere e(phase) has only kinks (a
  // step more or less inside contact, the clamp). The cusp's width in time is dt / N, so
  // the error depends on N t_c/dt: measured, 0.15 (N t_c/dt)^{-5/4} of the loss 1 - alpha^2
  // from 5 to 1000 steps per contact and q from 1e-4 to 0.07 (hertz_contact_test). At
  // N t_c/dt = 2^14 that is 8e-7 of the loss, and an evaluation costs ~2^14 steps whatever
  // t_c/dt. At least 8 phases (from 2048 steps per contact): the error there is below
  // 1e-7 of the loss, and the calibration at max_steps_per_contact takes ~0.5 s.
  return static_cast<int>(std::clamp(std::ceil(hertz_phase_samples / steps_per_contact), 8.0, 4096.0));
}

double hertz_fewest_steps_per_contact() {
  // X = 3 (1.5 k d^{1/2}) dt^2 / mu = 4, X at t_c/dt = 1 over (t_c/dt)^2. Above it the
  // stable damping always reaches alpha = 1: the undamped scheme loses energy near the
  // bound (<e^2> = 1 - 1.6e-4 there) and gains only from ~4.65 steps, where the limit
  // damping already undoes the gain (hertz_contact_test scans it).
  static const double fewest = [] {
    const double k = hertz_stiffness(ContactSpec{}.contact_time, 1);
    return std::sqrt(close_packed_x(k, ContactSpec{}.contact_time, 1) / 4);
  }();
  return fewest;
}

double hertz_lowest_restitution(double steps_per_contact) {
  if (!(steps_per_contact >= hertz_fewest_steps_per_contact() && steps_per_contact <= max_steps_per_contact))
    throw std::invalid_argument("steps per contact " + format(steps_per_contact) +
                                " (--steps-per-contact) accepts no restitution for the Hertz law (needs " +
                                format(round_to(hertz_fewest_steps_per_contact(), 4, true)) + " to " +
                                format(max_steps_per_contact) + ")");
  // At the spec's default t_c: in units of it every t_c gives the same.
  const Scheme s(ContactSpec{1, ContactSpec{}.contact_time, steps_per_contact});
  const double floor = hertz_lowest_accepted_restitution;
  if (s.bracket(floor * floor, 0, s.at(0))) return floor;
  return std::sqrt(s.at(s.limit).mean_square);
}

LawCalibration<HertzSpringDashpot> HertzSpringDashpot::calibrate(const ContactSpec& spec) {
  check_spec(spec);
  const double alpha = spec.restitution, target = alpha * alpha;
  if (alpha < hertz_lowest_accepted_restitution) refuse_unreachable(spec);
  const Scheme scheme(spec);
  HertzSpringDashpot law{scheme.stiffness, 0};
  PhaseStatistics stats = scheme.at(0);

  // Where the undamped scheme already loses at least what is asked, gamma stays 0. Else:
  // on [0, limit] every phase's e falls with gamma (hertz_contact_test checks <e^2> on a
  // grid), so a bracket holds exactly one root.
  if (stats.mean_square - target > tolerance(alpha)) {
    const auto b = scheme.bracket(target, tolerance(alpha), stats);
    if (!b) refuse_unreachable(spec);
    double lo = b->lo, hi = b->hi;
    PhaseStatistics at_lo = b->at_lo, at_hi = b->at_hi;
    // Illinois regula falsi: <e^2>(gamma) is smooth between the kinks of its samples, so
    // it converges in ~10 evaluations where bisection takes ~50. f_lo, f_hi are the
    // excesses it interpolates (halved when one end is kept twice running).
    double f_lo = at_lo.mean_square - target, f_hi = at_hi.mean_square - target;
    int kept = 0;  // -1: lo was replaced last, +1: hi was
    for (int it = 0; it < 200 && f_hi < 0; ++it) {
      double mid = (lo * f_hi - hi * f_lo) / (f_hi - f_lo);
      if (!(mid > lo && mid < hi)) mid = 0.5 * (lo + hi);
      if (!(mid > lo && mid < hi)) break;
      const PhaseStatistics at_mid = scheme.at(mid);
      const double f = at_mid.mean_square - target;
      if (f > 0) {
        lo = mid, at_lo = at_mid, f_lo = f;
        if (kept == -1) f_hi /= 2;
        kept = -1;
      } else {
        hi = mid, at_hi = at_mid, f_hi = f;
        if (kept == 1) f_lo /= 2;
        kept = 1;
      }
      // Round-off of a sum of squares near 1.
      if (std::abs(f) <= 1e-15 || hi - lo <= 4 * std::numeric_limits<double>::epsilon() * hi) break;
    }
    const bool low = std::abs(at_lo.mean_square - target) < std::abs(at_hi.mean_square - target);
    law.damping = low ? lo : hi;
    stats = low ? at_lo : at_hi;
  }

  LawCalibration<HertzSpringDashpot> c{law, stats, 0, std::nullopt};
  const double loss = 1 - target;
  c.spread_fraction = loss > 0 ? c.restitution.variance() / loss : 0;
  if (c.spread_fraction > spread_warning_fraction) {
    const double q = (1 - alpha) / 2;
    c.warning = "--q " + format(q) + " at --steps-per-contact " + format(spec.steps_per_contact) +
                ": the Hertz restitution's spread over contact phases, var(e) = " +
                format(c.restitution.variance(), 3) + ", is " + format(100 * c.spread_fraction, 3) +
                "% of the energy loss 1 - alpha^2 = " + format(loss, 3) +
                "; the loss is matched, but collisions differ by more than they dissipate and <e> = " +
                format(c.restitution.mean, 10) + " is below alpha = " + format(alpha, 10) +
                "; raise --steps-per-contact or --q";
  }
  return c;
}

}  // namespace shaker
