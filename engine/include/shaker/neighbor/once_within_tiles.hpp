#pragma once
// A list that holds a pair of disks once where one thread handles both. The full list
// holds each pair twice, once in each disk's row, so that a row's scan gives its disk's
// whole force and no thread writes to another's disks. Within one tile of the step's
// sweep (a block of consecutive disks, dem/tile_sweep.hpp) one thread computes both
// disks' forces, so the second entry is only a second scan of the same distance: the pair
// is kept in the lower disk's row alone, and the force pass gives its force to both. A
// pair across tiles keeps both entries. At the paper's sizes a tile is 30 diameters wide
// or more and ~90% of the pairs lie within one: each step scans ~55% of the entries.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "shaker/neighbor/neighbor_list.hpp"

namespace shaker {

// Whether disks i and j lie in one tile of `tile` consecutive disks.
inline bool in_one_tile(std::uint32_t i, std::uint32_t j, std::size_t tile) { return i / tile == j / tile; }

// Drops each entry (i, j) with j < i in i's tile, in place, and sets list.once_within. A
// list where that is done already stays as it is. `kept_from`, if given, gets each kept
// entry's index in the list before. Returns the entries kept whose pair lies in one tile
// (each stands for two entries of the full list).
std::size_t list_once_within_tiles(NeighborList& list, std::size_t tile,
                                   std::vector<std::uint32_t>* kept_from = nullptr);

// The entries of the full list of the same pairs: those of `list`, and a second for each
// pair of one tile that only its lower disk's row holds.
std::size_t full_list_entries(const NeighborList& list, std::size_t tile);

}  // namespace shaker
