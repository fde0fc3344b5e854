#pragma once
// What a scene asks of a contact law (restitution, contact time, time step), and what a
// law's calibration gives back: the law, and the restitution the scheme as integrated
// returns over the phases at which contacts begin within a step.
#include <algorithm>
#include <optional>
#include <string>

namespace shaker {

// The mechanics every law's calibration shares. Two unit-mass disks in contact move along
// their line of centres as one body of reduced mass 1/2.
inline constexpr double pair_reduced_mass = 0.5;
// A disk among six touching neighbours (close packing): the packing's stiffest normal mode
// is this many times one contact's stiffness, so the explicit step's stability and the
// damping's stable limit are set there, not by a lone pair.
inline constexpr double close_packed_factor = 3.0;

struct ContactSpec {
  double restitution = 0.96;     // alpha = 1 - 2 q
  double contact_time = 0.01;    // t_c (a law whose contacts last longer at slower impacts: at speed_scale)
  double steps_per_contact = 20; // t_c / dt
  // Hard-disk matching (matched_spring_dashpot.hpp) up to this approach speed (the reach is
  // capped there); read by the matched law only.
  double matched_up_to_speed = 0;
  // The gas's thermal speed sqrt(T / m): the impact speed at which a law whose contact time
  // depends on the impact speed (Hertz) lasts contact_time.
  double speed_scale = 1;
  double time_step() const { return contact_time / steps_per_contact; }
};

// The calibration's cost grows linearly with t_c/dt (a contact lasts that many steps);
// at this bound it takes ~0.1 s, and var(e) is ~1e-11 of the energy loss, far below
// anything a run can resolve.
inline constexpr double max_steps_per_contact = 1e5;

// var(e) above this fraction of the energy loss 1 - alpha^2 gives a warning.
inline constexpr double spread_warning_fraction = 0.01;

// Restitution of the discrete scheme for one head-on binary collision, over the phase at
// which the contact begins (uniform in [0, 1)).
struct PhaseStatistics {
  double mean = 0;         // <e>
  double mean_square = 0;  // <e^2>; 1 - <e^2> is the mean fraction of energy lost
  double min = 0;
  double max = 0;
  double spread() const { return max - min; }
  double variance() const { return std::max(0.0, mean_square - mean * mean); }  // >= 0 despite rounding
};

// v with `digits` significant digits, for the calibrations' messages. (contact_spec.cpp)
std::string format_significant(double v, int digits = 6);

// The checks every law's calibration makes first: a restitution in (0, 1] (--q), a
// positive finite contact time (--tc), a positive number of steps per contact no larger
// than max_steps_per_contact (--steps-per-contact). Throws std::invalid_argument, one line
// naming the flag. (contact_spec.cpp)
void check_common_spec(const ContactSpec& spec);

template <class Law>
struct LawCalibration {
  Law law;
  PhaseStatistics restitution;  // of the law as integrated, over contact phases
  // var(e) / (1 - alpha^2): the share of the energy loss a mean-restitution calibration
  // would miss, and how far (as a fraction of 1 - alpha) <e> sits below alpha. 0 at alpha = 1.
  double spread_fraction = 0;
  // One line when spread_fraction > spread_warning_fraction.
  std::optional<std::string> warning;
};

}  // namespace shaker
