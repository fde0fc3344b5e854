#pragma once
// What the DEM asks of a contact law between two identical disks (diameter 1, mass 1).
// The law owns everything about a contact: where it begins and ends, the state it keeps
// while it lasts, its force, its stored energy, its calibration to the restitution as
// the engine integrates it, its name and the parameters a run records.
//
// A law whose contacts keep no state (History = NoHistory) is in contact while the disks
// overlap, r < 1, and gives:
//   name, summary                     its --contact-law name and one line for --help
//   calibrate(spec)                   the law for a ContactSpec, as integrated (static)
//   largest_reach()                   0: how far beyond r = 1 a contact can begin
//   force(r, u, history)              at centre distance r and approach speed u
//   potential_energy(r, history)      stored at centre distance r
//   parameters()                      (name, value) pairs the run records
// A law with per-contact state also says how a contact begins and when it ends
// (ContactLawWithHistory). The engine keeps one History per neighbor-list entry, carries
// it across list builds (dem/entry_state.hpp), and saves it by the fields it declares, so
// that neither the engine nor the checkpoint knows what the fields mean.
#include <array>
#include <concepts>
#include <optional>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>
#include <vector>

#include "shaker/contact/contact_spec.hpp"

namespace shaker {

// Force of one contact, and its non-conservative part: the force beyond the conservative
// one. Its work is the energy the contact dissipates.
struct ContactForce {
  double normal_force;       // >= 0, along the line of centres, pushing the disks apart
  double dissipative_force;  // normal_force minus the conservative force
};

// A pair within a law's reach, at the step its contact may begin.
struct ContactApproach {
  double r;               // centre distance
  double approach_speed;  // -(v_i - v_j) . n, with the engine's half-step velocities
  double dvx, dvy;        // v_i - v_j
  double dt;              // the time step
};

// The per-contact state of a law whose contacts keep none.
struct NoHistory {};

// One field of a law's History, as a checkpoint holds it: a column of doubles named
// `name`, one value per list entry; `problem(value, law)` says what is wrong with a saved
// value ("is outside [0, 1]"), empty if nothing.
template <class Law>
struct HistoryField {
  const char* name;
  double Law::History::*member;
  std::string (*problem)(double value, const Law& law);
};

using ContactParameters = std::vector<std::pair<std::string, double>>;

template <class L>
concept ContactLaw = std::copyable<L> && std::is_trivially_copyable_v<typename L::History> &&
                     requires(const L law, const typename L::History& h, double r, double u, const ContactSpec& spec) {
                       { L::name } -> std::convertible_to<std::string_view>;
                       { L::summary } -> std::convertible_to<std::string_view>;
                       { L::calibrate(spec) } -> std::same_as<LawCalibration<L>>;
                       { law.largest_reach() } -> std::same_as<double>;
                       { law.force(r, u, h) } -> std::same_as<ContactForce>;
                       { law.potential_energy(r, h) } -> std::convertible_to<double>;
                       { law.parameters() } -> std::same_as<ContactParameters>;
                     };

template <class L>
inline constexpr bool keeps_history = !std::is_same_v<typename L::History, NoHistory>;

// A law with per-contact state. History{} is "not in contact"; `fields` lists every
// double of History (the checkpoint saves those, and only those).
//   in_contact(h)            whether h is a contact's
//   begin_bound(closing)     a contact that has not begun can begin only at r < 1 + this,
//                            with closing = -(v_i - v_j) . (x_i - x_j) >= r u for r >= 1
//                            (no square root: the engine scans every entry with it)
//   begin(approach)          the contact's state if it begins at this step, else nullopt
//   end_reach(h)             a contact lasts while r < 1 + this
template <class L>
concept ContactLawWithHistory =
    ContactLaw<L> && keeps_history<L> &&
    requires(const L law, const typename L::History& h, double closing, const ContactApproach& a) {
      { L::fields.size() } -> std::convertible_to<std::size_t>;
      { L::fields[0] } -> std::convertible_to<HistoryField<L>>;
      { law.in_contact(h) } -> std::same_as<bool>;
      { law.begin_bound(closing) } -> std::same_as<double>;
      { law.begin(a) } -> std::same_as<std::optional<typename L::History>>;
      { law.end_reach(h) } -> std::same_as<double>;
    };

template <class L>
concept AnyContactLaw = ContactLaw<L> && (!keeps_history<L> || ContactLawWithHistory<L>);

}  // namespace shaker
