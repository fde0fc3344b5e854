#pragma once
// Which per-contact quantities the force loop accumulates. Chosen at compile time from the
// observers of a scene: a scene that does not count collisions keeps no contact flags and
// does no counting work.
#include <tuple>

namespace shaker {

struct PairNeeds {
  bool contacts = false;     // contacts begun (disk-disk collisions)
  bool dissipation = false;  // energy lost in contacts
  bool virial = false;       // sum of x_ij F_ij,x (collisional p_xx)

  constexpr PairNeeds operator|(PairNeeds o) const {
    return {contacts || o.contacts, dissipation || o.dissipation, virial || o.virial};
  }
};

// The union of the pair tallies of a tuple of observers: the engine's template argument.
template <class Tuple>
struct PairNeedsOf;
template <class... Observers>
struct PairNeedsOf<std::tuple<Observers...>> {
  static constexpr PairNeeds value = (PairNeeds{} | ... | Observers::pair_needs);
};
template <class Tuple>
inline constexpr PairNeeds pair_needs_of = PairNeedsOf<Tuple>::value;

}  // namespace shaker
