#pragma once
// The particle arrays in a small HDF5 file, in the checkpoints' layout: the benchmarks'
// cached starting states, and the state handed to a benchmark run in another process.
#include <filesystem>

#include "shaker/state/particles.hpp"

namespace shaker::bench {

// Written beside `path` and renamed, so a reader never sees a partial file.
void save_state(const Particles& p, const std::filesystem::path& path);
Particles load_state(const std::filesystem::path& path);

}  // namespace shaker::bench
