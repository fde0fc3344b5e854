#pragma once
// The grid of square-ish cells no smaller than a given size that the cell-list builder
// bins disks into, and that the adapted skin's pair density is counted on.
#include <algorithm>
#include <cmath>

#include "shaker/state/box.hpp"

namespace shaker {

struct CellGrid {
  int nx = 1, ny = 1;
  double inv_wx = 1, inv_wy = 1;

  CellGrid(const Box& box, double cell_size) {
    nx = std::max(1, static_cast<int>(box.lx / cell_size));
    ny = std::max(1, static_cast<int>(box.ly / cell_size));
    inv_wx = nx / box.lx;
    inv_wy = ny / box.ly;
  }
  // Particles pushed slightly past a wall during a step are binned into the edge cell.
  int cx(double x) const { return std::clamp(static_cast<int>(x * inv_wx), 0, nx - 1); }
  int cy(double y) const { return std::clamp(static_cast<int>(std::floor(y * inv_wy)), 0, ny - 1); }
  // Column-major: the paper's boxes are wide, so neighbors in the next column of cells
  // are ~ny cells away in memory rather than ~nx.
  int cell(double x, double y) const { return cx(x) * ny + cy(y); }
  int cells() const { return nx * ny; }
};

}  // namespace shaker
