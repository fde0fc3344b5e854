#pragma once
// A run's starting disks read from a file instead of drawn from the seed (--initial-state):
// a state written by a user (the datasets x, y, vx, vy and optionally id at the file's
// root; shaker.write_state in Python writes one), or a shaker run's last particle snapshot
// (/snapshots/NNNNNN, --snapshot-every), so that a run can start where another ended.
#include <cstddef>
#include <string>

#include "shaker/state/box.hpp"
#include "shaker/state/particles.hpp"

namespace shaker {

// The number of disks in the state `path` holds, read without reading the disks. Throws
// std::invalid_argument, naming the file, for a file that holds no state.
std::size_t state_file_count(const std::string& path);

// The disks of the state `path` holds, indexed by id (a snapshot's own order is its
// engine's): positions and velocities at the state's time; forces zero. Throws
// std::invalid_argument, naming the file and the dataset, for a file that holds no state,
// arrays of unequal length, or ids that are not a permutation of 0..N-1.
Particles read_state_file(const std::string& path);

// Writes `p`'s positions, velocities and ids at the root of a new file `path` (a file
// read_state_file reads). Throws if the file exists.
void write_state_file(const std::string& path, const Particles& p);

// The first reason `p` cannot start a run in `box`, or an empty string: a value that is
// not finite, a centre through a wall (outside [1/2, ly - 1/2] by more than round-off), or
// two disks closer than 1 - max_overlap (their centres' distance; the hard disks take
// max_overlap = 0, beyond round-off). Positions are wrapped into the box along the
// periodic x first.
std::string starting_state_problem(Particles& p, const Box& box, double max_overlap);

}  // namespace shaker
