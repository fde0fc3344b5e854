#pragma once
// The disks' disk-weighted pair density: pairs per disk per unit area, sum over squares of
// N_s (N_s - 1) / A_s, over N. The adapted skin (adaptive_skin.hpp) reads from it how many
// entries a shell wider than the present one would add. The squares are blocks of whole
// cells of a CellGrid, about density_square diameters a side: wide enough to hold pairs
// beyond the peak at contact, narrow enough for a dense layer. The cell-list builder sums
// the density from the cells it has just filled, without a second pass over the disks;
// the k-d tree builder and a state read back bin the positions on the same grid, which
// gives the same bits.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <span>
#include <vector>

#include "shaker/neighbor/cell_grid.hpp"
#include "shaker/state/box.hpp"
#include "shaker/util/parallel.hpp"

namespace shaker {

inline constexpr double density_square = 3;

// The disks binned on `grid`: start[c] is the first of cell c's in the cells' order
// (column-major, as the cell-list builder sorts them), start[cells] their number.
inline double pair_density_of_cells(const CellGrid& grid, const Box& box, std::span<const std::uint32_t> start) {
  const std::uint32_t n = start.back();
  if (n < 2) return 0;
  const int kx = std::max(1, static_cast<int>(std::lround(density_square * grid.inv_wx)));
  const int ky = std::max(1, static_cast<int>(std::lround(density_square * grid.inv_wy)));
  const auto columns = static_cast<std::size_t>((grid.nx + kx - 1) / kx);
  const int rows = (grid.ny + ky - 1) / ky;
  const double wx = box.lx / grid.nx, wy = box.ly / grid.ny;
  // Each column of squares on its own, joined in column order: the same bits for any split.
  std::vector<double> column_sum(columns);
  for_each_block(columns, [&](std::size_t b, std::size_t e) {
    std::vector<std::uint32_t> in_square(rows);
    for (std::size_t column = b; column < e; ++column) {
      const int x0 = static_cast<int>(column) * kx, x1 = std::min(grid.nx, x0 + kx);
      std::fill(in_square.begin(), in_square.end(), 0);
      // A square's part in one column of cells is a run of consecutive cells.
      for (int cx = x0; cx < x1; ++cx) {
        const std::uint32_t* first = start.data() + static_cast<std::size_t>(cx) * grid.ny;
        for (int r = 0; r < rows; ++r) in_square[r] += first[std::min(grid.ny, (r + 1) * ky)] - first[r * ky];
      }
      double sum = 0;
      for (int r = 0; r < rows; ++r) {
        const std::uint64_t c = in_square[r];
        const double area = (x1 - x0) * wx * ((std::min(grid.ny, (r + 1) * ky) - r * ky) * wy);
        if (c > 1) sum += static_cast<double>(c * (c - 1)) / area;
      }
      column_sum[column] = sum;
    }
  }, 16, 64);
  double total = 0;
  for (const double s : column_sum) total += s;
  return total / n;
}

// The same for the disks at (x, y), binned here on the grid of `cell_size`.
inline double pair_density(const std::vector<double>& x, const std::vector<double>& y, const Box& box,
                           double cell_size) {
  const CellGrid grid(box, cell_size);
  std::vector<std::uint32_t> start(grid.cells() + 1, 0);
  for (std::size_t i = 0; i < x.size(); ++i) ++start[grid.cell(x[i], y[i]) + 1];
  std::partial_sum(start.begin(), start.end(), start.begin());
  return pair_density_of_cells(grid, box, start);
}

}  // namespace shaker
