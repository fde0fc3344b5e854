#pragma once
// Checkpoints: the engine state, the observers' accumulators and the number of rows each
// output dataset held, in <out>.checkpoint. Written to a temporary file, sealed with an
// integrity header (checkpoint_integrity.hpp), synced and renamed, so a crash while
// writing leaves the previous checkpoint intact.
//
// Reading trusts nothing: the header is checked before HDF5 sees the file, and every field
// is checked before an engine does (checkpoint_validation.hpp). Whatever is wrong is
// thrown as one CheckpointError, "no checkpoint <path>" or "damaged checkpoint <path>:
// <what is wrong>", never a crash.
#include <functional>
#include <map>
#include <string>

#include "shaker/ed/ed_engine.hpp"
#include "shaker/io/checkpoint_error.hpp"
#include "shaker/io/h5_file.hpp"
#include "shaker/dem/dem_state.hpp"

namespace shaker {

struct DemSettings;

// Where the checkpoint of the run writing `out` lives.
inline std::string checkpoint_path_for(const std::string& out) { return out + ".checkpoint"; }

// Every particle array (positions, half-step velocities, forces, ids), in the group `g`.
// Reading throws std::runtime_error unless every array has the length of x.
void write_particles(hid_t g, const Particles& p);
Particles read_particles(hid_t g);

// Counts are stored as int64; reading one throws std::runtime_error if it is negative (as
// unsigned it would be huge: a negative step count would have the run wait for ever for
// its next step). The other reads refuse what is not finite.
std::uint64_t read_count_attribute(hid_t loc, const std::string& name);
double read_finite_attribute(hid_t loc, const std::string& name);

// Reading throws std::runtime_error on a negative count or a non-finite value.
void write_ledger(hid_t loc, const Ledger& l);
Ledger read_ledger(hid_t loc);

// The engines' states, in the group `loc` of a checkpoint. Reading throws CheckpointError
// unless the state is consistent in itself (dem_state_problem, ed_state_problem); with the
// settings the run continues under, it must fit them too, and only then is it safe to
// give to the engine (an ED cell index, for one, is checked against the grid only there).
// Settings that are themselves invalid throw std::invalid_argument, as the engines would.
void write_engine_state(hid_t loc, const DemState& s);
void write_engine_state(hid_t loc, const EdState& s);
DemState read_dem_state(hid_t loc);
DemState read_dem_state(hid_t loc, const DemSettings& settings);
EdState read_ed_state(hid_t loc);
EdState read_ed_state(hid_t loc, const EdSettings& settings);

// `save_state(file)` adds the engine's state under /engine and the observers' under
// /observers, and closes every object it opens: the file is then closed and sealed.
void write_checkpoint(const std::string& path, const std::string& config,
                      const std::map<std::string, std::size_t>& output_rows,
                      const std::function<void(hid_t)>& save_state);

struct LoadedCheckpoint {
  h5::File file;  // in memory, read-only; engine and observers load themselves from it
  std::string config;
  std::map<std::string, std::size_t> output_rows;
};
// Both check the integrity header first, and throw CheckpointError: missing when the file
// does not exist, damaged (or outdated) when it cannot be trusted.
LoadedCheckpoint read_checkpoint(const std::string& path);
std::string read_checkpoint_config(const std::string& path);

}  // namespace shaker
