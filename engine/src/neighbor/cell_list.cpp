// Cell-list builder: bin particles into cells no smaller than the cutoff, then search the
// 3 x 3 block of cells around each particle.
#include <algorithm>

#include "candidate_scan.hpp"
#include "shaker/neighbor/cell_binning.hpp"
#include "shaker/neighbor/cell_grid.hpp"
#include "shaker/neighbor/neighbor_list.hpp"
#include "shaker/neighbor/pair_density.hpp"
#include "shaker/util/parallel.hpp"
#include "shaker/util/scratch_vector.hpp"

namespace shaker {

std::vector<std::uint32_t> cell_order(const Particles& p, const Box& box, double cell_size) {
  return bin_by_cell(p, CellGrid(box, cell_size)).sorted;
}

void build_cell_list(const Particles& p, const Box& box, double cutoff, NeighborList& out, EntryCounts* counts,
                     std::size_t once_within, ListPart range) {
  const CellGrid grid(box, cutoff);
  const std::size_t n = p.size();
  // The candidates, binned by cell: every disk, or those the part sees.
  CellBinning cells;
  if (range.seen.empty()) {
    cells = bin_by_cell(p, grid);
  } else {
    Particles seen;
    seen.x.resize(range.seen.size());
    seen.y.resize(range.seen.size());
    for (std::size_t k = 0; k < range.seen.size(); ++k) {
      seen.x[k] = p.x[range.seen[k]];
      seen.y[k] = p.y[range.seen[k]];
    }
    cells = bin_by_cell(seen, grid);
    for (std::uint32_t& i : cells.sorted) i = range.seen[i];
  }
  const std::size_t binned = cells.sorted.size();
  const double rc2 = cutoff * cutoff;
  // The candidates' coordinates in cell order, so that the search streams them.
  scratch_vector<double> xs(binned), ys(binned);
  for_each_block(binned, [&](std::size_t b, std::size_t e) {
    for (std::size_t k = b; k < e; ++k) {
      xs[k] = p.x[cells.sorted[k]];
      ys[k] = p.y[cells.sorted[k]];
    }
  });
  // The stencil's offsets along a periodic axis: -1, 0, 1 with 3 cells or more; with 2
  // (a box of exactly 3 cutoffs can round down to 2 cells) -1 and 0, which are both
  // columns, since +1 is the same as -1; with 1 only the cell itself.
  const int x_first = grid.nx >= 2 ? -1 : 0, x_last = grid.nx >= 3 ? 1 : 0;
  const int y_first = (!box.periodic_y || grid.ny >= 2) ? -1 : 0, y_last = (!box.periodic_y || grid.ny >= 3) ? 1 : 0;
  // With 3 cells or more along a periodic axis, a pair closer than the cutoff (at most one
  // cell) is seen through the image of the stencil cell it lies in, so each stencil cell
  // gets one shift of the candidates (a box length across the seam) instead of a minimum
  // image per pair. With fewer, the minimum image per pair.
  const bool shift_x = grid.nx >= 3, shift_y = box.periodic_y && grid.ny >= 3;

  // The stencil of particle i: up to 9 ranges of sorted positions, each with the shift
  // its candidates are seen with.
  struct Range {
    std::uint32_t begin, end;
    double sx, sy;
  };
  // The shift of a stencil cell at `unwrapped` (its index before wrapping) along an axis
  // of `cells` cells and length `length`: a box length across the seam, else none.
  auto shift_of = [](bool shifted, int unwrapped, int cells, double length) {
    if (!shifted || (unwrapped >= 0 && unwrapped < cells)) return 0.0;
    return unwrapped < 0 ? -length : length;
  };
  // A stencil cell's index along an axis of `cells` cells, from one within a cell of it:
  // a compare, not the division of a modulo (three of them a row).
  auto wrap = [](int unwrapped, int cells) {
    return unwrapped < 0 ? unwrapped + cells : unwrapped >= cells ? unwrapped - cells : unwrapped;
  };
  auto stencil = [&](std::size_t i, Range* ranges) {
    int count = 0;
    const int cx = grid.cx(p.x[i]), cy = grid.cy(p.y[i]);
    for (int dx = x_first; dx <= x_last; ++dx) {
      const int unwrapped = cx + dx;
      const int column = wrap(unwrapped, grid.nx) * grid.ny;
      const double sx = shift_of(shift_x, unwrapped, grid.nx, box.lx);
      if (!box.periodic_y) {
        // With walls in y the three cells of a column around i are consecutive in the
        // column-major order: one contiguous range.
        const int y0 = std::max(cy - 1, 0), y1 = std::min(cy + 1, grid.ny - 1);
        ranges[count++] = {cells.start[column + y0], cells.start[column + y1 + 1], sx, 0.0};
        continue;
      }
      for (int dy = y_first; dy <= y_last; ++dy) {
        const int unwrapped_y = cy + dy;
        const int c = column + wrap(unwrapped_y, grid.ny);
        const double sy = shift_of(shift_y, unwrapped_y, grid.ny, box.ly);
        ranges[count++] = {cells.start[c], cells.start[c + 1], sx, sy};
      }
    }
    return count;
  };

  // Appends to `row` every candidate closer than the cutoff, without branches on the
  // outcome: each candidate is written, and kept by the count (candidate_scan.hpp, eight
  // at a time where the compiler targets AVX-512); with once_within, not the
  // disks of i's block below i (their row holds the pair). `Counted`: also counts the
  // pairs within the radii of `counts`, in both rows whatever once_within, and the entries
  // of pairs in one block, into `tally`: from the distances of the row's kept entries, kept
  // beside them in `dist2` (a store per candidate, where counting every candidate cost a
  // quarter of the build), an entry of a pair in one block counting for both rows.
  const double inner2 = counts ? counts->inner * counts->inner : 0;
  const double middle2 = counts ? counts->middle * counts->middle : 0;
  struct Tally {
    std::uint64_t inner = 0, middle = 0, once = 0;
  };
  auto gather_row = [&]<bool Counted>(std::size_t i, scratch_vector<std::uint32_t>& row, scratch_vector<double>& dist2,
                                      Tally& tally) {
    Range ranges[9];
    const int count = stencil(i, ranges);
    std::size_t candidates = 0;
    for (int r = 0; r < count; ++r) candidates += ranges[r].end - ranges[r].begin;
    std::size_t kept = row.size();
    const std::size_t row_start = kept;
    row.resize(kept + candidates + detail::CandidateScan::slack);
    std::uint32_t* __restrict into = row.data();
    if constexpr (Counted) dist2.resize(candidates + detail::CandidateScan::slack);
    double* __restrict row_dist2 = dist2.data();  // of candidate `kept` at kept - row_start
    const double* __restrict cx = xs.data();
    const double* __restrict cy = ys.data();
    const std::uint32_t* __restrict id = cells.sorted.data();
    const double xi = p.x[i], yi = p.y[i];
    const auto self = static_cast<std::uint32_t>(i);
    // Disks of [lo, self) are listed in their own rows, and [lo, hi) is i's block.
    const auto lo = static_cast<std::uint32_t>(once_within ? i - i % once_within : i);
    const auto hi = static_cast<std::uint32_t>(once_within ? std::min(n, lo + once_within) : i);
    const detail::CandidateScan scan{cx, cy, id, rc2, self, lo};
    auto take = [&](std::uint32_t k, double d2) {
      kept = scan.template take<Counted>(k, d2, into, row_dist2, row_start, kept);
    };
    if (count == 3 && shift_x && !box.periodic_y && !detail::CandidateScan::vectorized) {
      // The three columns of a box with walls in y as one loop: each range's short loop
      // ends in a branch the predictor mostly misses, one loop ends in one. The range of
      // the t-th candidate is the number of range ends at or below t.
      const std::uint32_t end0 = ranges[0].end - ranges[0].begin, end1 = end0 + ranges[1].end - ranges[1].begin;
      const std::uint32_t total = end1 + ranges[2].end - ranges[2].begin;
      const std::uint32_t first[3] = {ranges[0].begin, ranges[1].begin - end0, ranges[2].begin - end1};
      const double qx[3] = {xi - ranges[0].sx, xi - ranges[1].sx, xi - ranges[2].sx};
      for (std::uint32_t t = 0; t < total; ++t) {
        const unsigned r = (t >= end0) + (t >= end1);
        const std::uint32_t k = t + first[r];
        const double dx = qx[r] - cx[k], dy = yi - cy[k];
        take(k, dx * dx + dy * dy);
      }
    } else if (shift_x && (shift_y || !box.periodic_y)) {
      for (int r = 0; r < count; ++r)
        kept = scan.template scan<Counted>(ranges[r].begin, ranges[r].end, xi - ranges[r].sx, yi - ranges[r].sy, into,
                                           row_dist2, row_start, kept);
    } else {
      for (int r = 0; r < count; ++r) {
        const Range& g = ranges[r];
        const double qx = xi - g.sx, qy = yi - g.sy;
        for (std::uint32_t k = g.begin; k < g.end; ++k) {
          const auto [dx, dy] = box.separation(qx - cx[k], qy - cy[k]);
          take(k, dx * dx + dy * dy);
        }
      }
    }
    row.resize(kept);
    if constexpr (Counted) {
      std::uint64_t inner = 0, middle = 0, once = 0;
      for (std::size_t q = row_start; q < kept; ++q) {
        const std::uint32_t j = into[q];
        const std::uint64_t in_block = (j > self) & (j < hi);  // listed here only: both rows
        const double d2 = row_dist2[q - row_start];
        inner += (d2 < inner2) * (1 + in_block);
        middle += (d2 < middle2) * (1 + in_block);
        once += in_block;
      }
      tally.inner += inner;
      tally.middle += middle;
      tally.once += once;
    }
  };

  // One pass: each block of particles gathers its rows into its own buffer, and counts
  // each row's length into offsets[i + 1]; the buffers are then laid end to end, and each
  // block turns its lengths into offsets on the way. Rows come out nearly sorted
  // (particles are kept in cell order), which an insertion sort finishes in about one pass.
  out.cutoff = cutoff;
  out.once_within = once_within;
  const std::size_t row_begin = std::min(range.begin, n), row_end = std::max(row_begin, std::min(range.end, n));
  const std::size_t filled = row_end - row_begin;
  out.offsets.assign(n + 1, 0);
  const std::size_t grain = default_grain;
  std::vector<scratch_vector<std::uint32_t>> block_rows((filled + grain - 1) / grain);
  std::vector<Tally> block_tally(block_rows.size());
  for_each_block(filled, [&](std::size_t kb, std::size_t ke) {
    const std::size_t b = row_begin + kb, e = row_begin + ke;
    scratch_vector<std::uint32_t>& rows = block_rows[kb / grain];
    scratch_vector<double> dist2;
    Tally tally;  // written to block_tally once: neighbouring blocks' tallies share a cache line
    rows.reserve(16 * (e - b));
    for (std::size_t i = b; i < e; ++i) {
      const std::size_t first = rows.size();
      if (counts)
        gather_row.template operator()<true>(i, rows, dist2, tally);
      else
        gather_row.template operator()<false>(i, rows, dist2, tally);
      for (std::size_t k = first + 1; k < rows.size(); ++k) {
        const std::uint32_t v = rows[k];
        std::size_t m = k;
        for (; m > first && rows[m - 1] > v; --m) rows[m] = rows[m - 1];
        rows[m] = v;
      }
      out.offsets[i + 1] = static_cast<std::uint32_t>(rows.size() - first);
    }
    block_tally[kb / grain] = tally;
  }, grain);
  std::vector<std::uint32_t> block_start(block_rows.size() + 1, 0);
  for (std::size_t k = 0; k < block_rows.size(); ++k)
    block_start[k + 1] = block_start[k] + static_cast<std::uint32_t>(block_rows[k].size());
  out.neighbors.resize(block_start.back());
  for_each_block(filled, [&](std::size_t kb, std::size_t ke) {
    const auto& rows = block_rows[kb / grain];
    std::uint32_t offset = block_start[kb / grain];
    std::copy(rows.begin(), rows.end(), out.neighbors.begin() + offset);
    for (std::size_t i = row_begin + kb; i < row_begin + ke; ++i) out.offsets[i + 1] = offset += out.offsets[i + 1];
  }, grain);
  // The rows after the range are empty: they end where the range's last one does.
  std::fill(out.offsets.begin() + row_end + 1, out.offsets.end(), block_start.back());
  if (counts) {
    counts->within_inner = counts->within_middle = counts->listed_once = 0;
    for (const Tally& t : block_tally)
      counts->within_inner += t.inner, counts->within_middle += t.middle, counts->listed_once += t.once;
    if (range.seen.empty()) counts->pair_density = pair_density_of_cells(grid, box, cells.start);
  }
}

}  // namespace shaker
