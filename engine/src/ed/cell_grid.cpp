#include "shaker/ed/cell_grid.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace shaker::ed {

namespace {
// Cells of at least `cell` (times the margin) across `length`, at least `fewest` where
// cells of one diameter allow it.
int cells_along(double length, double cell, int fewest) {
  const int widest = static_cast<int>(std::floor(length / (cell * CellGrid::margin)));
  const int narrowest = static_cast<int>(std::floor(length / CellGrid::margin));
  return std::min(narrowest, std::max(fewest, widest));
}
}  // namespace

void CellGrid::check_fits(const Box& box) {
  const int fewest = periodic_cells_at_least;
  if (!(cells_along(box.lx, 1, fewest) >= fewest) || (box.periodic_y && !(cells_along(box.ly, 1, fewest) >= fewest))) {
    std::ostringstream m;
    m << "box " << box.lx << " x " << box.ly << " is narrower than " << fewest << " cells of " << margin
      << " along a periodic side (event-driven engine)";
    throw std::invalid_argument(m.str());
  }
  if (!box.periodic_y && !(box.ly >= 1)) {
    std::ostringstream m;
    m << "box height ly = " << box.ly << " leaves no room for a disk between the walls";
    throw std::invalid_argument(m.str());
  }
}

CellGrid::CellGrid(const Box& box, double side) : lx_(box.lx), ly_(box.ly), periodic_y_(box.periodic_y) {
  check_fits(box);
  nx_ = cells_along(box.lx, side, periodic_cells_at_least);
  ny_ = std::max(1, cells_along(box.ly, side, box.periodic_y ? periodic_cells_at_least : 3));
  wx_ = box.lx / nx_;
  wy_ = box.ly / ny_;
  head_.assign(static_cast<std::size_t>(nx_) * ny_, none);
}

void CellGrid::assign(const std::vector<double>& x, const std::vector<double>& y) {
  const std::size_t n = x.size();
  std::fill(head_.begin(), head_.end(), none);
  links_.assign(n, Link{});
  for (std::size_t i = 0; i < n; ++i) {
    const int cx = std::clamp(static_cast<int>(std::floor(x[i] / wx_)), 0, nx_ - 1);
    const int cy = std::clamp(static_cast<int>(std::floor(y[i] / wy_)), 0, ny_ - 1);
    link(static_cast<std::uint32_t>(i), cx, cy);
  }
}

bool CellGrid::step(std::uint32_t i, int axis, int direction) {
  int cx = links_[i].column, cy = links_[i].row;
  int& moved = axis == 0 ? cx : cy;
  const int cells = axis == 0 ? nx_ : ny_;
  moved += direction;
  const bool wrapped = moved < 0 || moved >= cells;
  if (wrapped) moved = moved < 0 ? cells - 1 : 0;
  unlink(i);
  link(i, cx, cy);
  return wrapped;
}

void CellGrid::move(std::uint32_t i, std::uint32_t cell) {
  unlink(i);
  link(i, column(cell), row(cell));
}

void CellGrid::link(std::uint32_t i, int cx, int cy) {
  std::uint32_t& head = head_[cell_at(cx, cy)];
  links_[i] = {.next = head, .prev = none, .column = cx, .row = cy};
  if (head != none) links_[head].prev = i;
  head = i;
}

void CellGrid::unlink(std::uint32_t i) {
  const Link l = links_[i];
  if (l.prev != none)
    links_[l.prev].next = l.next;
  else
    head_[cell_at(l.column, l.row)] = l.next;
  if (l.next != none) links_[l.next].prev = l.prev;
  links_[i] = Link{};
}

std::size_t CellGrid::memory_bytes() const {
  return head_.capacity() * sizeof(std::uint32_t) + links_.capacity() * sizeof(Link);
}

}  // namespace shaker::ed
