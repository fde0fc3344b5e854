#pragma once
// Hertzian spring-dashpot between identical disks (diameter 1, mass 1), in contact while
// they overlap (r < 1), with overlap d = 1 - r and approach speed u:
//
//   f = max(0, k d^{3/2} + gamma d^{1/4} u)                   (repulsive, never attractive)
//
// The damping grows with the overlap as d^{1/4} (Tsuji, Tanaka & Ishida, Powder Technol.
// 71, 239 (1992)) because that is the form that keeps the restitution independent of the
// impact speed: rescaling d by the elastic collision's deepest overlap (~ v^{4/5}) and time
// by its duration (~ v^{-1/5}) turns mu d'' = -k d^{3/2} - gamma d^{1/4} d' into one
// equation for every impact speed v. A dashpot linear in u alone (gamma u) would make slow
// collisions, which last longer, lossier than fast ones, so that the restitution would
// depend on the gas's temperature. In the scheme as integrated only the time step breaks that
// invariance (a contact at speed v lasts (t_c/dt) (speed_scale/v)^{1/5} steps), which
// the calibration's tests measure (docs/contact-laws.md).
//
// What t_c means. A Hertzian contact has no intrinsic duration: an elastic head-on
// collision at impact speed v lasts 2.943275 d_max / v with d_max = (5 mu v^2 / (4 k))^{2/5},
// so slower impacts last longer, as v^{-1/5}. The law's t_c (spec.contact_time) is the
// duration of the elastic head-on collision at spec.speed_scale (the gas's thermal speed),
// which fixes k; the steps per contact are counted there too. The dashpot lengthens the
// contact a little (by 0.4% at alpha = 0.96, 7% at 0.6, in continuous time).
//
// What the calibration matches (hertz_calibration.cpp): gamma such that the phase average
// <e^2> of the scheme as integrated (head_on_collision.hpp: velocity Verlet, damping at
// the half-step velocity, the clamp), at impact speed speed_scale, is alpha^2: 1 - <e^2>
// is the fraction of energy a collision loses on average, and that sets the temperature.
//
// The non-conservative part of its force (ContactForce::dissipative_force) is f - k d^{3/2}:
// the dashpot's while it acts, and -k d^{3/2} while the clamp holds f at zero.
#include <algorithm>
#include <cmath>
#include <string_view>

#include "shaker/contact/contact_law.hpp"

namespace shaker {

struct HertzSpringDashpot {
  double stiffness = 0;  // k: f = k d^{3/2} undamped
  double damping = 0;    // gamma: the dashpot is gamma d^{1/4} per unit approach speed

  using History = NoHistory;
  static constexpr std::string_view name = "hertz";
  static constexpr std::string_view summary =
      "Hertzian spring-dashpot k d^3/2 + gamma d^1/4 u, in contact from touching; t_c is the contact time at "
      "the thermal speed";
  static LawCalibration<HertzSpringDashpot> calibrate(const ContactSpec& spec);  // hertz_calibration.cpp

  double largest_reach() const { return 0; }

  // d sqrt(d) and a double square root rather than std::pow: this is the engine's hot loop.
  // The engine asks only in contact (r < 1); at r >= 1 the force is 0, not NaN.
  ContactForce force(double r, double approach_speed, NoHistory) const {
    const double d = std::max(0.0, 1 - r);
    const double root = std::sqrt(d);
    const double elastic = stiffness * d * root;
    const double f = std::max(0.0, elastic + damping * std::sqrt(root) * approach_speed);
    return {f, f - elastic};
  }
  // The spring's work: the integral of k d^{3/2} over the overlap.
  double potential_energy(double r, NoHistory) const {
    const double d = std::max(0.0, 1 - r);
    return 0.4 * stiffness * d * d * std::sqrt(d);
  }
  ContactParameters parameters() const { return {{"stiffness", stiffness}, {"damping", damping}}; }
};

static_assert(ContactLaw<HertzSpringDashpot>);

// The elastic head-on collision mu d'' = -k d^{3/2} at impact speed v lasts
// hertz_collision_duration d_max / v, d_max = (5 mu v^2 / (4 k))^{2/5}: twice the integral
// of dx / sqrt(1 - x^{5/2}) over [0, 1], (4/5) sqrt(pi) Gamma(2/5) / Gamma(9/10).
inline constexpr double hertz_collision_duration = 2.9432751843247047;
// The fastest impacts a thermal gas sees often, in units of its thermal speed: the time
// step must be stable for a close-packed cluster at the deepest overlap of a head-on
// collision this fast.
inline constexpr double hertz_fastest_impact = 4;
// The lowest restitution calibrate accepts at any t_c/dt. Below it the dashpot holds the
// disks for several t_c (a contact at e = 0.01 lasts 5.6 t_c, at 5e-5 ~130 t_c): heavily
// damped, they separate only as fast as the spring balances the dashpot.
inline constexpr double hertz_lowest_accepted_restitution = 0.01;
// Phase samples times t_c/dt in the calibration's phase average (hertz_phase_count).
inline constexpr double hertz_phase_samples = 16384;

// Duration of the elastic head-on collision at this impact speed (continuous time).
double hertz_contact_time(double stiffness, double impact_speed);
// The k whose elastic head-on collision at speed_scale lasts contact_time.
double hertz_stiffness(double contact_time, double speed_scale);
// Midpoint samples over contact phases the calibration averages e^2 over.
int hertz_phase_count(double steps_per_contact);
// Fewest t_c/dt calibrate accepts: below it the close-packed step map at the deepest
// overlap of a collision at hertz_fastest_impact times the speed scale is unstable even
// undamped.
double hertz_fewest_steps_per_contact();
// Smallest restitution calibrate accepts at this t_c/dt (it depends on nothing else).
// Throws std::invalid_argument where t_c/dt accepts none.
double hertz_lowest_restitution(double steps_per_contact);

}  // namespace shaker
