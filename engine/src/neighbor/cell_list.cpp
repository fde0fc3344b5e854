// Cell-list builder: bin particles into cells no smaller than the cutoff, then search the
// 3 x 3 block of cells around each particle.
#include <algorithm>
#include <numeric>

#include "shaker/neighbor/neighbor_list.hpp"
#include "shaker/util/parallel.hpp"

namespace shaker {

namespace {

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

// Counting sort of particle indices by cell.
struct Binning {
  std::vector<std::uint32_t> start;   // size cells + 1
  std::vector<std::uint32_t> sorted;  // particle indices, cell by cell, stable
};

Binning bin(const Particles& p, const CellGrid& grid) {
  const std::size_t n = p.size();
  std::vector<std::uint32_t> cell_of(n);
  for_each_block(n, [&](std::size_t b, std::size_t e) {
    for (std::size_t i = b; i < e; ++i) cell_of[i] = grid.cell(p.x[i], p.y[i]);
  });
  Binning out;
  out.start.assign(grid.cells() + 1, 0);
  for (std::size_t i = 0; i < n; ++i) ++out.start[cell_of[i] + 1];
  std::partial_sum(out.start.begin(), out.start.end(), out.start.begin());
  std::vector<std::uint32_t> fill(out.start.begin(), out.start.end() - 1);
  out.sorted.resize(n);
  for (std::size_t i = 0; i < n; ++i) out.sorted[fill[cell_of[i]]++] = static_cast<std::uint32_t>(i);
  return out;
}

}  // namespace

std::vector<std::uint32_t> cell_order(const Particles& p, const Box& box, double cell_size) {
  return bin(p, CellGrid(box, cell_size)).sorted;
}

void build_cell_list(const Particles& p, const Box& box, double cutoff, NeighborList& out) {
  const CellGrid grid(box, cutoff);
  const Binning cells = bin(p, grid);
  const std::size_t n = p.size();
  const double rc2 = cutoff * cutoff;
  // The stencil's offsets along a periodic axis: -1, 0, 1 with 3 cells or more; with 2
  // (a box of exactly 3 cutoffs can round down to 2 cells) -1 and 0, which are both
  // columns, since +1 is the same as -1; with 1 only the cell itself.
  const int x_first = grid.nx >= 2 ? -1 : 0, x_last = grid.nx >= 3 ? 1 : 0;
  const int y_first = (!box.periodic_y || grid.ny >= 2) ? -1 : 0, y_last = (!box.periodic_y || grid.ny >= 3) ? 1 : 0;

  // Visits every candidate j of particle i once, in a fixed order. With walls in y the
  // three cells of a column around i are consecutive in the column-major order, so each
  // column is one contiguous range of the sorted particles.
  auto for_candidates = [&](std::size_t i, auto&& visit) {
    const int cx = grid.cx(p.x[i]), cy = grid.cy(p.y[i]);
    auto visit_range = [&](std::uint32_t begin, std::uint32_t end) {
      for (std::uint32_t k = begin; k < end; ++k) {
        const std::uint32_t j = cells.sorted[k];
        if (j != i && squared_distance(p, box, i, j) < rc2) visit(j);
      }
    };
    for (int dx = x_first; dx <= x_last; ++dx) {
      const int column = ((cx + dx + grid.nx) % grid.nx) * grid.ny;
      if (!box.periodic_y) {
        const int y0 = std::max(cy - 1, 0), y1 = std::min(cy + 1, grid.ny - 1);
        visit_range(cells.start[column + y0], cells.start[column + y1 + 1]);
        continue;
      }
      for (int dy = y_first; dy <= y_last; ++dy) {
        const int c = column + (cy + dy + grid.ny) % grid.ny;
        visit_range(cells.start[c], cells.start[c + 1]);
      }
    }
  };

  // One pass: each block of particles gathers its rows into its own buffer; the buffers
  // are then laid end to end.
  out.cutoff = cutoff;
  out.offsets.assign(n + 1, 0);
  const std::size_t grain = default_grain;
  std::vector<std::vector<std::uint32_t>> block_rows((n + grain - 1) / grain);
  for_each_block(n, [&](std::size_t b, std::size_t e) {
    std::vector<std::uint32_t>& rows = block_rows[b / grain];
    rows.reserve(8 * (e - b));
    for (std::size_t i = b; i < e; ++i) {
      const std::size_t first = rows.size();
      for_candidates(i, [&](std::uint32_t j) { rows.push_back(j); });
      std::sort(rows.begin() + first, rows.end());
      out.offsets[i + 1] = static_cast<std::uint32_t>(rows.size() - first);
    }
  }, grain);
  std::partial_sum(out.offsets.begin(), out.offsets.end(), out.offsets.begin());
  out.neighbors.resize(out.offsets[n]);
  for_each_block(n, [&](std::size_t b, std::size_t) {
    const auto& rows = block_rows[b / grain];
    std::copy(rows.begin(), rows.end(), out.neighbors.begin() + out.offsets[b]);
  }, grain);
}

}  // namespace shaker
