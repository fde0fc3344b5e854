// Two passes over blocks of rows: the kept entries of each row counted, then copied to
// their place in a new array. A row is sorted, so the entries it drops (the disks of its
// tile below its own) are one run of it, and so are those it keeps of its tile.
#include "shaker/neighbor/once_within_tiles.hpp"

#include <algorithm>
#include <numeric>

#include "shaker/util/parallel.hpp"

namespace shaker {

namespace {
// Row i of the full list in three runs: [begin, drop) below i's tile or in another tile,
// [drop, keep) the disks of its tile below i, [keep, end) the rest; [keep, across) of
// them in its tile.
struct RowRuns {
  std::uint32_t begin, drop, keep, across, end;
};
RowRuns runs_of(const NeighborList& list, std::size_t i, std::size_t tile) {
  const std::uint32_t* j = list.neighbors.data();
  const std::size_t lo = i - i % tile, hi = std::min(lo + tile, list.rows());
  RowRuns r{list.offsets[i], 0, 0, 0, list.offsets[i + 1]};
  r.drop = r.begin;
  while (r.drop < r.end && j[r.drop] < lo) ++r.drop;
  r.keep = r.drop;
  while (r.keep < r.end && j[r.keep] < i) ++r.keep;
  r.across = r.keep;
  while (r.across < r.end && j[r.across] < hi) ++r.across;
  return r;
}
}  // namespace

void build_neighbor_list(NeighborMethod method, const Particles& p, const Box& box, double cutoff,
                         NeighborList& out, EntryCounts* counts, std::size_t once_within, ListPart part) {
  if (method == NeighborMethod::cell_list) return build_cell_list(p, box, cutoff, out, counts, once_within, part);
  if (part.begin > 0 || part.end < p.size() || !part.seen.empty())
    throw std::invalid_argument("the k-d tree neighbor list lists every disk's row: use the cell list where a run is divided over ranks");
  build_kd_tree_list(p, box, cutoff, out, counts);
  if (once_within == 0) return;
  const std::size_t once = list_once_within_tiles(out, once_within);
  if (counts) counts->listed_once = once;
}

std::size_t list_once_within_tiles(NeighborList& list, std::size_t tile, std::vector<std::uint32_t>* kept_from) {
  const std::size_t n = list.rows();
  std::vector<std::uint32_t> kept(n + 1);
  kept[0] = 0;
  for_each_block(n, [&](std::size_t b, std::size_t e) {
    for (std::size_t i = b; i < e; ++i) {
      const RowRuns r = runs_of(list, i, tile);
      kept[i + 1] = (r.end - r.begin) - (r.keep - r.drop);
    }
  });
  std::partial_sum(kept.begin(), kept.end(), kept.begin());
  std::vector<std::uint32_t> neighbors(kept[n]);
  if (kept_from) kept_from->resize(kept[n]);
  std::vector<std::size_t> once_in_block((n + default_grain - 1) / default_grain, 0);
  for_each_block(n, [&](std::size_t b, std::size_t e) {
    std::size_t once = 0;
    for (std::size_t i = b; i < e; ++i) {
      const RowRuns r = runs_of(list, i, tile);
      const auto from = list.neighbors.begin();
      auto to = std::copy(from + r.begin, from + r.drop, neighbors.begin() + kept[i]);
      std::copy(from + r.keep, from + r.end, to);
      if (kept_from) {
        auto at = kept_from->begin() + kept[i];
        for (std::uint32_t m = r.begin; m < r.drop; ++m) *at++ = m;
        for (std::uint32_t m = r.keep; m < r.end; ++m) *at++ = m;
      }
      once += r.across - r.keep;
    }
    once_in_block[b / default_grain] = once;
  });
  list.offsets.swap(kept);
  list.neighbors.swap(neighbors);
  list.once_within = tile;
  return std::accumulate(once_in_block.begin(), once_in_block.end(), std::size_t{0});
}

std::size_t NeighborList::pairs() const {
  return (once_within == 0 ? neighbors.size() : full_list_entries(*this, once_within)) / 2;
}

std::size_t full_list_entries(const NeighborList& list, std::size_t tile) {
  std::size_t entries = list.neighbors.size();
  for (std::uint32_t i = 0; i < list.rows(); ++i)
    for (std::uint32_t m = list.offsets[i]; m < list.offsets[i + 1]; ++m) {
      const std::uint32_t j = list.neighbors[m];
      if (!(i < j && in_one_tile(i, j, tile))) continue;
      const auto begin = list.neighbors.begin() + list.offsets[j], end = list.neighbors.begin() + list.offsets[j + 1];
      entries += !std::binary_search(begin, end, i);
    }
  return entries;
}

}  // namespace shaker
