#pragma once
// Full Verlet list in compressed-row form: row i holds every j != i closer than the
// cutoff (contact distance 1 plus skin) when the list was built, sorted by j. A full list
// lets each particle gather its own force, so sums run in a fixed order whatever the
// thread count; at the paper's densities a disk has ~0.2 pairs, so the doubled pair work
// is cheap next to the per-particle integration.
#include <cstdint>
#include <vector>

#include "shaker/state/box.hpp"
#include "shaker/state/particles.hpp"

namespace shaker {

struct NeighborList {
  std::vector<std::uint32_t> offsets;    // size N + 1
  std::vector<std::uint32_t> neighbors;  // size offsets[N]
  double cutoff = 0;

  std::size_t rows() const { return offsets.empty() ? 0 : offsets.size() - 1; }
  std::size_t pairs() const { return neighbors.size() / 2; }
};

enum class NeighborMethod { cell_list, kd_tree };

// What the adapted skin (neighbor/adaptive_skin.hpp) needs from a build: the entries of
// the list closer than two radii (inner <= middle <= the cutoff), counted from the
// distances the build computes anyway, and the disks' pair density on the grid of the
// cutoff (neighbor/pair_density.hpp).
struct EntryCounts {
  double inner = 0, middle = 0;
  std::uint64_t within_inner = 0, within_middle = 0;
  double pair_density = 0;
};

// Builds `out` for the current positions. x (and y if periodic) must lie in the box. With
// `counts`, also counts its entries within the two radii there.
void build_cell_list(const Particles& p, const Box& box, double cutoff, NeighborList& out,
                     EntryCounts* counts = nullptr);
void build_kd_tree_list(const Particles& p, const Box& box, double cutoff, NeighborList& out,
                        EntryCounts* counts = nullptr);

inline void build_neighbor_list(NeighborMethod method, const Particles& p, const Box& box,
                                double cutoff, NeighborList& out, EntryCounts* counts = nullptr) {
  if (method == NeighborMethod::cell_list)
    build_cell_list(p, box, cutoff, out, counts);
  else
    build_kd_tree_list(p, box, cutoff, out, counts);
}

// Permutation new_to_old that orders particles by cell (column by column along x), stable
// within a cell, so that particles close in space are close in memory.
std::vector<std::uint32_t> cell_order(const Particles& p, const Box& box, double cell_size);

// Squared distance with the box's periodicity.
inline double squared_distance(const Particles& p, const Box& box, std::size_t i, std::size_t j) {
  return box.separation(p.x[i] - p.x[j], p.y[i] - p.y[j]).squared();
}

}  // namespace shaker
