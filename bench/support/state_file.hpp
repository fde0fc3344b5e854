#pragma once
// Positions and velocities in a small HDF5 file: the benchmarks' cached starting states,
// and the state handed to a benchmark run in another process.
#include <filesystem>

#include "shaker/state/particles.hpp"

namespace shaker::bench {

// Written beside `path` and renamed, so a reader never sees a partial file.
void save_state(const Particles& p, const std::filesystem::path& path);
Particles load_state(const std::filesystem::path& path);  // forces zero, ids 0..N-1

}  // namespace shaker::bench
