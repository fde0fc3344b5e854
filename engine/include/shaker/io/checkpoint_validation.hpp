#pragma once
// Checks of an engine state loaded from a checkpoint, before an engine continues it. The
// engines index their arrays with the state's indices and trust its invariants, so a state
// that breaks one would crash them, hang, or run on to a wrong or NaN result. A checksum
// catches damage; these catch a file that is intact but wrong.
//
// Each function returns the first problem found, naming the field and the value
// ("list_neighbors[17] = 300 is not below the 300 disks"), or an empty string. The
// versions with settings check as well what only the run's settings tell: the box, the
// time step, the skin, the cells.
#include <string>

#include "shaker/ed/ed_engine.hpp"
#include "shaker/dem/dem_state.hpp"

namespace shaker {

struct DemSettings;

// Non-finite values and a negative time (the counters are unsigned here: a checkpoint's
// negative count is refused when read).
std::string ledger_problem(const Ledger& l);

// Lengths, finite values, ids a permutation of 0..N-1, the neighbor list in compressed-row
// form (offsets from 0 to the number of entries, nondecreasing; each row sorted, below N,
// without i itself), contact flags 0 or 1 and one per entry, every disk within the
// displacement bound of its position at the list build.
std::string dem_state_problem(const DemState& s);
// Also: time = steps * dt exactly; list cutoff 1 + skin; displacement bound <= skin / 2;
// reference positions in the box; centres between the walls at y = 0 and y = ly; the list
// equal to the one the settings' method builds from the reference positions; the contact
// flags equal to which entries touch now.
std::string dem_state_problem(const DemState& s, const DemSettings& settings);

// Lengths, finite values, ids a permutation, each disk's time between 0 and the engine's
// and its cell exit not before it; queue entries due not before the engine's time, for a
// disk below N and a partner that is another disk or one of ed::EventPartner's walls and
// cell exits; a pending cell exit for every disk that has one; event counts that add up
// (events = collisions + wall hits + cell exits + grazes, bottom hits = their sum per disk).
std::string ed_state_problem(const EdState& s);
// Also: cells on the settings' grid, each disk inside its cell and between the walls,
// no wall events in a box periodic in y, no two disks overlapping (beyond round-off).
std::string ed_state_problem(const EdState& s, const EdSettings& settings);

}  // namespace shaker
