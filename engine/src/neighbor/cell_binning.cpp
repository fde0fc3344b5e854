// The counting sort of disks by cell, in three parallel passes. A grid has more cells than
// disks at the paper's density (~0.25 disks a cell), so per-block counts of every cell
// would cost more than the sort; instead the cells are split into groups of consecutive
// cells, and the disks into blocks, at most `most_parts` of each, their sizes fixed by N
// and the grid alone:
//   1. each block finds its disks' cells and counts them per group;
//   2. each block files its disks into the groups' stretches of a staging array, in its
//      own slot of each (the slots laid out group by group, block by block);
//   3. each group sorts its stretch by cell, with one count per cell of the group.
// A stretch lists its disks block by block, so in index order, and the result is the
// serial stable sort's whatever the number of threads. Only the groups-by-blocks table
// of counts is summed on the calling thread.
#include "shaker/neighbor/cell_binning.hpp"

#include <algorithm>

#include "shaker/util/parallel.hpp"
#include "shaker/util/scratch_vector.hpp"

namespace shaker {

namespace {
constexpr std::size_t most_parts = 64;
constexpr std::size_t line_words = 16;  // uint32 counts a cache line holds
}  // namespace

CellBinning bin_by_cell(const Particles& p, const CellGrid& grid) {
  const std::size_t n = p.size();
  const auto cells = static_cast<std::size_t>(grid.cells());
  CellBinning out;
  out.start.resize(cells + 1);
  out.sorted.resize(n);
  const std::size_t block = std::max(default_grain, (n + most_parts - 1) / most_parts);
  const std::size_t blocks = (n + block - 1) / block;
  const std::size_t group = (cells + most_parts - 1) / most_parts;  // cells a group
  const std::size_t groups = (cells + group - 1) / group;
  // Row b: block b's count of disks per group, then the first place of its disks in each
  // group's stretch. Each row starts a cache line of its own.
  const std::size_t stride = (groups + line_words - 1) / line_words * line_words;
  std::vector<std::uint32_t> table(blocks * stride, 0);

  scratch_vector<std::uint32_t> cell_of(n);
  for_each_block(n, [&](std::size_t b, std::size_t e) {
    std::uint32_t* count = table.data() + b / block * stride;
    for (std::size_t i = b; i < e; ++i) {
      const auto c = static_cast<std::uint32_t>(grid.cell(p.x[i], p.y[i]));
      cell_of[i] = c;
      ++count[c / group];
    }
  }, block);

  std::vector<std::uint32_t> group_start(groups + 1);
  std::uint32_t place = 0;
  for (std::size_t g = 0; g < groups; ++g) {
    group_start[g] = place;
    for (std::size_t b = 0; b < blocks; ++b) {
      const std::uint32_t count = table[b * stride + g];
      table[b * stride + g] = place;
      place += count;
    }
  }
  group_start[groups] = place;

  scratch_vector<std::uint32_t> staged(n), staged_cell(n);
  for_each_block(n, [&](std::size_t b, std::size_t e) {
    std::uint32_t* next = table.data() + b / block * stride;
    for (std::size_t i = b; i < e; ++i) {
      const std::uint32_t c = cell_of[i];
      const std::uint32_t k = next[c / group]++;
      staged[k] = static_cast<std::uint32_t>(i);
      staged_cell[k] = c;
    }
  }, block);

  // The groups' passes touch every cell: parallel whenever the disks' passes are.
  const std::size_t serial_groups = n < serial_below ? groups + 1 : 1;
  for_each_block(groups, [&](std::size_t gb, std::size_t ge) {
    scratch_vector<std::uint32_t> next(group);
    for (std::size_t g = gb; g < ge; ++g) {
      const std::size_t c0 = g * group, c1 = std::min(cells, c0 + group);
      std::uint32_t* start = out.start.data();
      std::fill(start + c0, start + c1, 0);
      for (std::uint32_t k = group_start[g]; k < group_start[g + 1]; ++k) ++start[staged_cell[k]];
      std::uint32_t first = group_start[g];
      for (std::size_t c = c0; c < c1; ++c) {
        const std::uint32_t count = start[c];
        start[c] = next[c - c0] = first;
        first += count;
      }
      for (std::uint32_t k = group_start[g]; k < group_start[g + 1]; ++k)
        out.sorted[next[staged_cell[k] - c0]++] = staged[k];
    }
  }, 1, serial_groups);
  out.start[cells] = static_cast<std::uint32_t>(n);
  return out;
}

}  // namespace shaker
