#pragma once
// Verlet list in compressed-row form: row i holds every j != i closer than the cutoff
// (contact distance 1 plus skin) when the list was built, sorted by j. The builders make
// a full list, each pair in both rows, so that each disk can gather its own force and sums
// run in a fixed order whatever the thread count; the engine then lists a pair once where
// one thread handles both disks (once_within, neighbor/once_within_tiles.hpp).
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "shaker/state/box.hpp"
#include "shaker/state/particles.hpp"

namespace shaker {

struct NeighborList {
  std::vector<std::uint32_t> offsets;    // size N + 1
  std::vector<std::uint32_t> neighbors;  // size offsets[N]
  double cutoff = 0;
  // 0: every pair in both rows. Else a pair whose disks lie in one block of this many
  // consecutive disks is in the lower disk's row only (neighbor/once_within_tiles.hpp).
  std::size_t once_within = 0;

  std::size_t rows() const { return offsets.empty() ? 0 : offsets.size() - 1; }
  std::size_t pairs() const;  // half the full list's entries (once_within_tiles.cpp)
  // f(j) for every disk j paired with disk i: its row, and where pairs are listed once,
  // the lower disks of i's block whose rows hold i. For checks, not for steps.
  template <class F>
  void for_each_partner(std::uint32_t i, F&& f) const {
    for (std::uint32_t m = offsets[i]; m < offsets[i + 1]; ++m) f(neighbors[m]);
    if (once_within == 0) return;
    for (std::uint32_t k = static_cast<std::uint32_t>(i / once_within * once_within); k < i; ++k)
      for (std::uint32_t m = offsets[k]; m < offsets[k + 1]; ++m)
        if (neighbors[m] == i) f(k);
  }
};

enum class NeighborMethod { cell_list, kd_tree };

// What the adapted skin (neighbor/adaptive_skin.hpp) needs from a build: the entries of
// the list closer than two radii (inner <= middle <= the cutoff), counted from the
// distances the build computes anyway, and the disks' pair density on the grid of the
// cutoff (neighbor/pair_density.hpp).
struct EntryCounts {
  double inner = 0, middle = 0;
  std::uint64_t within_inner = 0, within_middle = 0;  // of the full list, whatever once_within
  double pair_density = 0;
  std::uint64_t listed_once = 0;  // entries of pairs listed once (once_within)
};

// The part of the list a build fills: the rows [begin, end) (past the last disk: to the
// last), from the disks `seen` (ascending indices; empty: every disk). Where one system is
// divided over ranks (dem/tile_ranks.hpp), each lists its own disks' rows from its own
// disks and its ghosts, which hold every disk within the cutoff of its own; the other
// rows stay empty, `counts` counts the rows filled, and its pair density is left to the
// caller (it is a function of every disk).
struct ListPart {
  std::size_t begin = 0, end = SIZE_MAX;
  std::span<const std::uint32_t> seen = {};
};

// Builds `out` for the current positions. x (and y if periodic) must lie in the box. With
// `counts`, also counts its entries within the two radii there. `once_within` > 0: a pair
// in one block of that many consecutive disks is listed in the lower disk's row only.
void build_cell_list(const Particles& p, const Box& box, double cutoff, NeighborList& out,
                     EntryCounts* counts = nullptr, std::size_t once_within = 0, ListPart part = {});
void build_kd_tree_list(const Particles& p, const Box& box, double cutoff, NeighborList& out,
                        EntryCounts* counts = nullptr);

// The k-d tree builder lists every row: a range short of them all is refused.
void build_neighbor_list(NeighborMethod method, const Particles& p, const Box& box, double cutoff,
                         NeighborList& out, EntryCounts* counts = nullptr, std::size_t once_within = 0,
                         ListPart part = {});

// Permutation new_to_old that orders particles by cell (column by column along x), stable
// within a cell, so that particles close in space are close in memory.
std::vector<std::uint32_t> cell_order(const Particles& p, const Box& box, double cell_size);

// Squared distance with the box's periodicity.
inline double squared_distance(const Particles& p, const Box& box, std::size_t i, std::size_t j) {
  return box.separation(p.x[i] - p.x[j], p.y[i] - p.y[j]).squared();
}

}  // namespace shaker
