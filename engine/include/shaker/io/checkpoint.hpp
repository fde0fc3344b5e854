#pragma once
// Checkpoints: the engine state, the observers' accumulators and the number of rows each
// output dataset held, in <out>.checkpoint. Written to a temporary file and renamed, so a
// crash while writing leaves the previous checkpoint intact.
#include <functional>
#include <map>
#include <string>

#include "shaker/io/h5_file.hpp"
#include "shaker/sim/engine_state.hpp"

namespace shaker {

// Where the checkpoint of the run writing `out` lives.
inline std::string checkpoint_path_for(const std::string& out) { return out + ".checkpoint"; }

void write_ledger(hid_t loc, const Ledger& l);
Ledger read_ledger(hid_t loc);

struct CheckpointContent {
  std::string config;  // the run's flags as a config file
  EngineState engine;
  std::map<std::string, std::size_t> output_rows;
};

// `save_observers(file)` adds the observers' state under /observers.
void write_checkpoint(const std::string& path, const CheckpointContent& c,
                      const std::function<void(hid_t)>& save_observers);

// Reads everything but the observers, which load themselves from `file()` of the result.
struct LoadedCheckpoint {
  h5::File file;
  CheckpointContent content;
};
LoadedCheckpoint read_checkpoint(const std::string& path);
std::string read_checkpoint_config(const std::string& path);

}  // namespace shaker
