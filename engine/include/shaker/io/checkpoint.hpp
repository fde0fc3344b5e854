#pragma once
// Checkpoints: the engine state, the observers' accumulators and the number of rows each
// output dataset held, in <out>.checkpoint. Written to a temporary file and renamed, so a
// crash while writing leaves the previous checkpoint intact.
#include <functional>
#include <map>
#include <string>

#include "shaker/ed/ed_engine.hpp"
#include "shaker/io/h5_file.hpp"
#include "shaker/sim/engine_state.hpp"

namespace shaker {

// Where the checkpoint of the run writing `out` lives.
inline std::string checkpoint_path_for(const std::string& out) { return out + ".checkpoint"; }

// Every particle array (positions, half-step velocities, forces, ids), in the group `g`.
void write_particles(hid_t g, const Particles& p);
Particles read_particles(hid_t g);

void write_ledger(hid_t loc, const Ledger& l);
Ledger read_ledger(hid_t loc);

// The engines' states, in the group `loc`.
void write_engine_state(hid_t loc, const EngineState& s);
void write_engine_state(hid_t loc, const EdState& s);
EngineState read_dem_state(hid_t loc);
EdState read_ed_state(hid_t loc);

// `save_state(file)` adds the engine's state under /engine and the observers' under
// /observers.
void write_checkpoint(const std::string& path, const std::string& config,
                      const std::map<std::string, std::size_t>& output_rows,
                      const std::function<void(hid_t)>& save_state);

struct LoadedCheckpoint {
  h5::File file;  // engine and observers load themselves from it
  std::string config;
  std::map<std::string, std::size_t> output_rows;
};
LoadedCheckpoint read_checkpoint(const std::string& path);
std::string read_checkpoint_config(const std::string& path);

}  // namespace shaker
