#pragma once
// Disks sorted by the cell of a CellGrid they lie in, as the cell-list builder and the
// reordering by cell need them.
#include <cstdint>
#include <vector>

#include "shaker/neighbor/cell_grid.hpp"
#include "shaker/state/particles.hpp"
#include "shaker/util/scratch_vector.hpp"

namespace shaker {

struct CellBinning {
  scratch_vector<std::uint32_t> start;  // size cells + 1: cell c holds sorted[start[c] .. start[c + 1])
  std::vector<std::uint32_t> sorted;     // disk indices, cell by cell (column-major), ascending in a cell
};

// A stable counting sort by cell, in parallel; the same result for any number of threads.
CellBinning bin_by_cell(const Particles& p, const CellGrid& grid);

}  // namespace shaker
