#pragma once
// Everything a DemEngine needs to continue a trajectory bit for bit: the particles, the
// neighbor list with its reference positions, the state of its entries, and the ledger. The
// list is kept rather than rebuilt because rebuild times and reordering decide the order
// of force sums, and with it the last bits of the trajectory.
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "shaker/neighbor/neighbor_list.hpp"
#include "shaker/sim/ledger.hpp"
#include "shaker/state/particles.hpp"

namespace shaker {

struct DemState {
  Particles particles;
  std::vector<double> x_ref, y_ref;
  NeighborList list;
  std::vector<std::uint8_t> contact_flags;  // empty when the scene counts no collisions
  // The contact law's per-contact state, one column per field it declares (contact_law.hpp),
  // one value per list entry; empty for a law that keeps none.
  std::vector<std::pair<std::string, std::vector<double>>> contact_history;
  Ledger ledger;
  bool first_step = true;
  double displacement_bound = 0;  // bound on every disk's displacement since the list build
  // The list's skin and the step it was built at (the interval sets an adapted skin); 0 and
  // 0 in a state saved before the skin could adapt.
  double skin = 0;
  std::uint64_t last_build_step = 0;
  // The list's entries within 1 + contact reach of their disk at the build, and within
  // that plus skin / 2: an adapted skin's counts (0 without it).
  std::uint64_t entries_within_base = 0, entries_within_mid = 0;
};

// The skin of a saved list: the state's `skin`, or, in a state saved before the skin could
// adapt (skin 0), the list's cutoff less 1 + contact reach (to round-off).
inline double saved_list_skin(double skin, double list_cutoff, double contact_reach) {
  return skin > 0 ? skin : list_cutoff - 1 - contact_reach;
}

}  // namespace shaker
