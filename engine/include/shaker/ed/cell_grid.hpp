#pragma once
// Cells of the event-driven engine: a grid of cells no narrower than a disk diameter, so
// that two disks can touch only if their cells are neighbors (3 x 3 block), and a doubly
// linked list of the disks in each cell, so that a disk that crosses into the next cell
// moves in O(1) (Rapaport, The Art of Molecular Dynamics Simulation, sec. 14.3). Periodic
// in x, and in y when the box is; otherwise the rows of cells end at the walls.
#include <cstdint>
#include <vector>

#include "shaker/state/box.hpp"

namespace shaker::ed {

class CellGrid {
 public:
  static constexpr std::uint32_t none = 0xFFFFFFFFu;
  // Cells are a little wider than a diameter: a disk that round-off leaves a hair outside
  // its cell still finds every disk it can touch in the 3 x 3 block.
  static constexpr double margin = 1 + 1e-6;

  // Along a periodic side, with 3 cells the 3 x 3 block holds both images of a neighbor
  // across the seam, and a pair's collision is predicted for one image only: the other
  // image's collision is missed. From 4 cells on, a disk meets every neighbor through one
  // image while it stays in its cell.
  static constexpr int periodic_cells_at_least = 4;

  CellGrid() = default;
  // The widest cells no narrower than `side` (>= 1) that tile the box, but at least
  // periodic_cells_at_least along a periodic side and 3 along a walled one, where cells of
  // one diameter allow it. Throws std::invalid_argument if a periodic side holds fewer than
  // periodic_cells_at_least cells of one diameter or the box has no room for a disk
  // between the walls.
  CellGrid(const Box& box, double side);
  static void check_fits(const Box& box);

  // Puts every disk in the cell that holds (x[i], y[i]) (clamped to the grid).
  void assign(const std::vector<double>& x, const std::vector<double>& y);

  int nx() const { return nx_; }
  int ny() const { return ny_; }
  int column(std::uint32_t cell) const { return static_cast<int>(cell) % nx_; }
  int row(std::uint32_t cell) const { return static_cast<int>(cell) / nx_; }
  // A disk's cell, and its column and row, which are kept (no division at each event).
  std::uint32_t cell_of(std::uint32_t i) const { return cell_at(links_[i].column, links_[i].row); }
  int column_of(std::uint32_t i) const { return links_[i].column; }
  int row_of(std::uint32_t i) const { return links_[i].row; }

  // Sides of a column / row. The last one ends exactly at the box edge.
  double x_lo(int cx) const { return cx * wx_; }
  double x_hi(int cx) const { return cx + 1 == nx_ ? lx_ : (cx + 1) * wx_; }
  double y_lo(int cy) const { return cy * wy_; }
  double y_hi(int cy) const { return cy + 1 == ny_ ? ly_ : (cy + 1) * wy_; }

  // Moves disk i from its cell to the next along axis (0: x, 1: y) in `direction` (+1 or
  // -1); true if that step wraps through the periodic boundary. Not through a wall.
  bool step(std::uint32_t i, int axis, int direction);

  // Moves disk i from its cell to `cell`.
  void move(std::uint32_t i, std::uint32_t cell);

  // f(j) for every disk j in the 3 x 3 block of cells around disk i's, i included.
  template <class F>
  void for_each_near(std::uint32_t i, F&& f) const {
    const int cx = links_[i].column, cy = links_[i].row;
    const int columns[3] = {wrapped_column(cx - 1), cx, wrapped_column(cx + 1)};
    for (int dy = -1; dy <= 1; ++dy) {
      const int y = wrapped_row(cy + dy);
      if (y < 0) continue;
      for (const int x : columns) for_each_in(x, y, f);
    }
  }

  // f(j) for every disk j in the three cells that disk i's step into its cell, along axis
  // (0: x, 1: y) in `direction`, brought into its 3 x 3 block: the line of the block one
  // further in `direction` (none past a wall). With at least periodic_cells_at_least
  // cells along a periodic side, they were not in the block before.
  template <class F>
  void for_each_entering(std::uint32_t i, int axis, int direction, F&& f) const {
    const int cx = links_[i].column, cy = links_[i].row;
    if (axis == 0) {
      const int x = wrapped_column(cx + direction);
      for (int dy = -1; dy <= 1; ++dy)
        if (const int y = wrapped_row(cy + dy); y >= 0) for_each_in(x, y, f);
    } else if (const int y = wrapped_row(cy + direction); y >= 0) {
      for (int dx = -1; dx <= 1; ++dx) for_each_in(wrapped_column(cx + dx), y, f);
    }
  }

  std::size_t memory_bytes() const;

 private:
  std::uint32_t cell_at(int cx, int cy) const { return static_cast<std::uint32_t>(cy * nx_ + cx); }
  // A column or row one step outside the grid, wrapped by comparison, not %: this runs at
  // every event. A row past a wall is -1.
  int wrapped_column(int x) const { return x < 0 ? nx_ - 1 : (x >= nx_ ? 0 : x); }
  int wrapped_row(int y) const {
    if (y >= 0 && y < ny_) return y;
    return periodic_y_ ? (y < 0 ? ny_ - 1 : 0) : -1;
  }
  template <class F>
  void for_each_in(int cx, int cy, F& f) const {
    for (std::uint32_t j = head_[cell_at(cx, cy)]; j != none; j = links_[j].next) f(j);
  }
  void link(std::uint32_t i, int cx, int cy);
  void unlink(std::uint32_t i);

  int nx_ = 0, ny_ = 0;
  double wx_ = 0, wy_ = 0, lx_ = 0, ly_ = 0;
  bool periodic_y_ = false;
  // A disk's neighbors in its cell's list, and its cell: together, as they are read.
  struct Link {
    std::uint32_t next = none, prev = none;
    int column = -1, row = -1;
  };
  std::vector<std::uint32_t> head_;  // first disk of each cell
  std::vector<Link> links_;          // per disk
};

}  // namespace shaker::ed
