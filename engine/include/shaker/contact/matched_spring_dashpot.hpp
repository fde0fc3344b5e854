#pragma once
// The linear spring-dashpot matched to hard disks. A soft collision lasts about t_c, so
// the pair leaves on a trajectory that trails the hard disks' by a distance proportional
// to the approach speed u: soft disks act as hard disks of a smaller diameter, 1 - O(u t_c),
// which makes the driven gas hotter by an amount linear in t_c. A matched contact begins
// farther out, at the centre distance 1 + reach(u) with reach(u) = reach_per_speed u (u at
// the step the contact begins, then kept until it ends), where the scheme's outgoing
// trajectory is the hard collision's at distance 1. The spring and dashpot act on the
// overlap 1 + reach - r, so the restitution is unchanged, and a resting contact (u = 0)
// is the plain law's. reach_limit caps the reach (the neighbor list must see that far).
//
// Each contact keeps its reach, and the scale of its dashpot: a contact begun farther out
// than the hard disks touch approaches faster along its line of centres at the start than
// the hard pair would at touching (the line turns as they close in), and the scale brings
// its loss back to the hard collision's (damping_scale below).
#include <algorithm>
#include <array>
#include <cmath>
#include <optional>
#include <string>
#include <string_view>

#include "shaker/contact/contact_law.hpp"
#include "shaker/contact/linear_spring_dashpot.hpp"

namespace shaker {

struct MatchedSpringDashpot {
  LinearSpringDashpot spring;
  double reach_per_speed = 0;  // reach per unit approach speed
  double reach_limit = 0;      // the largest reach

  struct History {
    double reach = -1;          // of the contact; -1: not in contact
    double damping_scale = 1;   // of the contact's dashpot (1 when not in contact)
  };
  static const std::array<HistoryField<MatchedSpringDashpot>, 2> fields;  // below

  static constexpr std::string_view name = "matched";
  static constexpr std::string_view summary =
      "linear spring-dashpot whose contact begins farther out, by an amount set by its approach speed, so that "
      "the collision leaves on the hard disks' trajectory";
  static LawCalibration<MatchedSpringDashpot> calibrate(const ContactSpec& spec);  // restitution_calibration.cpp

  // How far beyond touching (r = 1) a contact approaching at `approach_speed` begins.
  double reach(double approach_speed) const {
    return std::min(reach_limit, reach_per_speed * std::max(0.0, approach_speed));
  }

  double largest_reach() const { return reach_limit; }
  bool in_contact(const History& h) const { return h.reach != -1; }
  // closing >= r u_n for r >= 1, so reach(closing) bounds the reach of the approach.
  double begin_bound(double closing) const { return reach(closing); }
  double end_reach(const History& h) const { return h.reach; }

  // A contact begins as it crosses in: at most one step's approach inside its reach. A
  // pair already deeper in (its approach sped up by a third disk while it sat within the
  // new reach) begins one step's approach inside where it is, else the spring would start
  // loaded and put energy in. A pair overlapping (r < 1) is in contact whatever its
  // motion, at reach 0, as with the plain law.
  std::optional<History> begin(const ContactApproach& a) const {
    const double start = std::max(0.0, std::min(reach(a.approach_speed), a.r - 1 + a.approach_speed * a.dt));
    if (!(a.r < 1 + start)) return std::nullopt;
    return History{start, start > 0 ? damping_scale(a.r, a.approach_speed, a.dvx, a.dvy) : 1};
  }

  ContactForce force(double r, double approach_speed, const History& h) const {
    return spring.evaluate(1 + h.reach - r, approach_speed, h.damping_scale);
  }
  double potential_energy(double r, const History& h) const { return spring.potential_energy(1 + h.reach - r); }
  ContactParameters parameters() const {
    return {{"stiffness", spring.stiffness},
            {"damping", spring.damping},
            {"reach_per_speed", reach_per_speed},
            {"reach_limit", reach_limit}};
  }

  // The dashpot, calibrated head-on, would take more energy than the hard collision takes,
  // (1 - alpha^2) of the normal kinetic energy at touching. Scaling the damping of this
  // contact by (u_n at touching / u_n now)^2 gives the hard loss to first order in the
  // damping. The straight flight keeps the relative speed w and the angular momentum r u_t,
  // so at touching u_n^2 = w^2 - (r u_t)^2; a pair that would miss as hard disks
  // (u_n^2 < 0 there) grazes undamped.
  static double damping_scale(double r, double approach, double dvx, double dvy) {
    const double w2 = dvx * dvx + dvy * dvy;
    const double tangential2 = std::max(0.0, w2 - approach * approach);
    const double at_touching2 = w2 - r * r * tangential2;
    return std::clamp(at_touching2 / (approach * approach), 0.0, 1.0);
  }
};

inline const std::array<HistoryField<MatchedSpringDashpot>, 2> MatchedSpringDashpot::fields{{
    {"contact_reach", &History::reach,
     [](double r, const MatchedSpringDashpot& law) -> std::string {
       if (!(r == -1 || (r >= 0 && std::isfinite(r)))) return "is neither -1 (no contact) nor a finite reach >= 0";
       return r > law.reach_limit ? "is beyond the largest reach " + std::to_string(law.reach_limit) : "";
     }},
    {"contact_damping_scale", &History::damping_scale,
     [](double s, const MatchedSpringDashpot&) -> std::string { return s >= 0 && s <= 1 ? "" : "is outside [0, 1]"; }},
}};

}  // namespace shaker
