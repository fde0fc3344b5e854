#pragma once
// The formats a checkpoint's engine state has had, and the one step from each to the next.
// A checkpoint's /engine group carries its format number as the attribute `state_format`;
// one without it is format 1. (The file around it has a format of its own, the integrity
// header's: checkpoint_integrity.hpp.) Every difference between formats is listed here,
// and the readers (checkpoint.cpp) read a field an older format may lack only where this
// says so.
//
// Format 1 (no number), as the builds before the number wrote it, may lack or hold in an
// older form:
//   DEM  skin, last_build_step, entries_within_base/mid: saved before the skin could adapt
//        (0: the list's skin is then its cutoff less 1 + contact reach, dem_state.hpp);
//        the list with every pair in both rows: brought to the engine's form, a pair
//        within one tile of the sweep in its lower disk's row alone, the state of its
//        entries with it (dem_state_from_format_1);
//        the matched law's columns contact_reach and contact_damping_scale, not named by a
//        contact_history attribute (format_1_contact_history).
//   ED   pair_time, pair_partner, pair_stamp: the engine then predicts every disk's
//        contacts again from the saved time (ed_engine.cpp), which continues the run
//        exactly but for the order of simultaneous events;
//        booked_body_force_work (no gravity: 0).
//   Both the ledger's body_force_work (no gravity: 0), in the engine's ledger and in the
//        observers' measurement windows.
// Format 2: all of the above present, the list in the engine's form.
#include <cstdint>
#include <string>
#include <vector>

#include "shaker/dem/dem_state.hpp"
#include "shaker/io/h5_file.hpp"

namespace shaker {

inline constexpr std::int64_t engine_state_format = 2;

// The format of the engine state in `engine_group`; throws std::runtime_error for one this
// build does not know (written by a newer build).
std::int64_t engine_state_format_of(hid_t engine_group);

// Format 1 -> 2 for a DEM state: the list in the engine's form, its entries' state with it.
void dem_state_from_format_1(DemState& s);

// The per-contact columns of a format 1 DEM state: the matched law's, where present.
std::vector<std::string> format_1_contact_history(hid_t engine_group);

}  // namespace shaker
