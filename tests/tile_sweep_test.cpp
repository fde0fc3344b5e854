// The sweep's order (tile_sweep.hpp): every tile drifts once and gets its forces once,
// and only after every tile its list rows reach has drifted, whatever the chunk count and
// however far the rows reach (neighbors across the periodic seam, or disks out of cell
// order).
#include <doctest/doctest.h>

#include <tbb/global_control.h>

#include <atomic>
#include <random>
#include <vector>

#include "shaker/dem/tile_sweep.hpp"
#include "shaker/util/parallel.hpp"

using namespace shaker;

namespace {

// A full list over n disks whose rows hold up to `per_row` neighbors within `reach`
// indices, and, with probability `far`, one anywhere.
NeighborList random_list(std::size_t n, std::size_t reach, int per_row, double far, unsigned seed) {
  std::mt19937 rng(seed);
  std::vector<std::vector<std::uint32_t>> rows(n);
  std::uniform_int_distribution<long> near(-static_cast<long>(reach), static_cast<long>(reach));
  std::uniform_int_distribution<std::size_t> any(0, n - 1);
  std::uniform_real_distribution<double> u(0, 1);
  auto link = [&](std::size_t i, std::size_t j) {
    if (i == j) return;
    rows[i].push_back(static_cast<std::uint32_t>(j));
    rows[j].push_back(static_cast<std::uint32_t>(i));
  };
  for (std::size_t i = 0; i < n; ++i) {
    for (int k = 0; k < per_row / 2; ++k) link(i, static_cast<std::size_t>((static_cast<long>(i + n) + near(rng)) % static_cast<long>(n)));
    if (u(rng) < far) link(i, any(rng));
  }
  NeighborList list;
  list.offsets.assign(n + 1, 0);
  for (std::size_t i = 0; i < n; ++i) {
    std::sort(rows[i].begin(), rows[i].end());
    rows[i].erase(std::unique(rows[i].begin(), rows[i].end()), rows[i].end());
    list.offsets[i + 1] = list.offsets[i] + static_cast<std::uint32_t>(rows[i].size());
    list.neighbors.insert(list.neighbors.end(), rows[i].begin(), rows[i].end());
  }
  return list;
}

struct Visits {
  int drifted = 0, forces = 0;
  bool forces_before_neighbors_drifted = false;
};

// Runs one sweep, recording for each tile when it drifted and whether its forces came
// after every tile its rows reach.
std::vector<Visits> sweep_once(TileSweep& sweep, const NeighborList& list, std::size_t chunks) {
  const std::size_t tiles = sweep.tiles();
  std::vector<std::atomic<int>> drifted(tiles);
  std::vector<Visits> v(tiles);
  sweep.run(
      chunks,
      [&](std::size_t t) {
        drifted[t].store(1, std::memory_order_release);
        ++v[t].drifted;
      },
      [&](std::size_t t) {
        ++v[t].forces;
        for (std::size_t i = sweep.first_disk(t); i < sweep.end_disk(t); ++i) {
          if (!drifted[sweep.tile_of(i)].load(std::memory_order_acquire)) v[t].forces_before_neighbors_drifted = true;
          for (std::uint32_t m = list.offsets[i]; m < list.offsets[i + 1]; ++m)
            if (!drifted[sweep.tile_of(list.neighbors[m])].load(std::memory_order_acquire))
              v[t].forces_before_neighbors_drifted = true;
        }
      });
  return v;
}

}  // namespace

TEST_CASE("every tile drifts once and gets its forces once, after the tiles its rows reach") {
  tbb::global_control threads(tbb::global_control::max_allowed_parallelism, 4);
  struct Case {
    const char* what;
    std::size_t n, reach;
    double far;
  };
  const Case cases[] = {
      {"rows within one tile's length (cell order), across the seam", 20 * TileSweep::disks_per_tile + 77, 300, 0},
      {"rows reaching three tiles away", 20 * TileSweep::disks_per_tile, 3 * TileSweep::disks_per_tile, 0},
      {"one disk in ten with a neighbor anywhere (out of cell order)", 12 * TileSweep::disks_per_tile + 5, 100, 0.1},
      {"fewer disks than a tile", TileSweep::disks_per_tile / 3, 40, 0.05},
  };
  for (const Case& c : cases) {
    const NeighborList list = random_list(c.n, c.reach, 6, c.far, 7);
    TileSweep sweep;
    sweep.plan(list);
    CHECK(sweep.tiles() == (c.n + TileSweep::disks_per_tile - 1) / TileSweep::disks_per_tile);
    for (std::size_t chunks : {1, 2, 3, 4, 64}) {
      const std::vector<Visits> v = sweep_once(sweep, list, chunks);
      int wrong_count = 0, too_early = 0;
      for (const Visits& t : v) {
        wrong_count += t.drifted != 1 || t.forces != 1;
        too_early += t.forces_before_neighbors_drifted;
      }
      INFO(c.what << ", " << chunks << " chunks");
      CHECK(wrong_count == 0);
      CHECK(too_early == 0);
    }
  }
}

TEST_CASE("a sweep is one parallel region, however late a chunk drifts") {
  tbb::global_control threads(tbb::global_control::max_allowed_parallelism, 4);
  const NeighborList list = random_list(40 * TileSweep::disks_per_tile, 300, 6, 0, 11);
  TileSweep sweep;
  sweep.plan(list);
  // The tiles of one chunk drift slowly (work, not a clock), so the other chunks end first
  // and leave their edge tiles that reach it to whichever chunk drifts last.
  for (std::size_t chunks : {2, 3, 4}) {
    for (std::size_t slow_chunk = 0; slow_chunk < chunks; ++slow_chunk) {
      INFO(chunks << " chunks, chunk " << slow_chunk << " slow");
      sweep.edge_tiles(chunks);  // sets the chunks' bounds
      const std::size_t slow_begin = sweep.chunk_begin(slow_chunk), slow_end = sweep.chunk_begin(slow_chunk + 1);
      std::vector<std::atomic<int>> drifted(sweep.tiles());
      std::vector<std::atomic<int>> forces(sweep.tiles());
      std::atomic<int> early{0};
      volatile double sink = 0;
      const std::uint64_t regions_before = parallel_regions_started();
      sweep.run(
          chunks,
          [&](std::size_t t) {
            if (t >= slow_begin && t < slow_end) {
              double x = 1;
              for (int k = 0; k < 200000; ++k) x = x * 1.0000001 + 1e-9;
              sink = sink + x;
            }
            drifted[t].store(1, std::memory_order_release);
          },
          [&](std::size_t t) {
            forces[t].fetch_add(1, std::memory_order_relaxed);
            for (const std::uint32_t u : sweep.reached(t))
              if (!drifted[u].load(std::memory_order_acquire)) early.fetch_add(1, std::memory_order_relaxed);
          });
      CHECK(parallel_regions_started() - regions_before == 1);
      int wrong = 0;
      for (std::size_t t = 0; t < sweep.tiles(); ++t) wrong += drifted[t].load() != 1 || forces[t].load() != 1;
      CHECK(wrong == 0);
      CHECK(early.load() == 0);
    }
  }
}

TEST_CASE("in cell order only the tiles at the chunk boundaries and the seam reach another chunk") {
  // Rows within a third of a tile: each tile reaches its two neighbors at most.
  const NeighborList list = random_list(32 * TileSweep::disks_per_tile, TileSweep::disks_per_tile / 3, 6, 0, 3);
  TileSweep sweep;
  sweep.plan(list);
  CHECK(sweep.edge_tiles(1) == 0);  // one chunk: the seam's tiles wait for the last tile, in the chunk
  for (std::size_t chunks : {2, 4}) {
    INFO(chunks << " chunks");
    CHECK(sweep.edge_tiles(chunks) <= 2 * chunks);
    CHECK(sweep.edge_tiles(chunks) >= chunks);
  }
}

TEST_CASE("small systems use fewer threads than are available") {
  NeighborList list;
  list.offsets.assign(3 * TileSweep::disks_per_tile + 1, 0);
  TileSweep sweep;
  sweep.plan(list);
  CHECK(sweep.chunks_for(16) == 1);
  list.offsets.assign(TileSweep::tiles_per_chunk * 5 * TileSweep::disks_per_tile + 1, 0);
  sweep.plan(list);
  CHECK(sweep.chunks_for(16) == 5);
  CHECK(sweep.chunks_for(2) == 2);
  CHECK(sweep.chunks_for(1) == 1);
}

TEST_CASE("the chunks' boundaries move towards the split at which the chunks would end together") {
  const NeighborList list = random_list(32 * TileSweep::disks_per_tile, 100, 6, 0, 5);
  TileSweep sweep;
  sweep.plan(list);
  CHECK(sweep.edge_tiles(2) >= 2);
  CHECK(sweep.chunk_begin(1) == 16);
  // Chunk 0 runs at 8 tiles per second, chunk 1 at 16: they end together at 32 / 3 tiles.
  const double speed[] = {8, 16};
  std::size_t previous = sweep.chunk_begin(1), largest_move = 0;
  for (int call = 0; call < 40; ++call) {
    std::vector<double> busy(2);
    for (std::size_t c = 0; c < 2; ++c) busy[c] = (sweep.chunk_begin(c + 1) - sweep.chunk_begin(c)) / speed[c];
    sweep.rebalance(busy);
    const std::size_t now = sweep.chunk_begin(1);
    largest_move = std::max(largest_move, now > previous ? now - previous : previous - now);
    previous = now;
  }
  CHECK(largest_move == 1);
  CHECK(sweep.chunk_begin(1) >= 10);
  CHECK(sweep.chunk_begin(1) <= 11);
  // Balanced speeds leave it where it is (no wandering within a tile).
  for (int call = 0; call < 40; ++call) {
    const std::size_t b = sweep.chunk_begin(1);
    sweep.rebalance({double(b) / speed[0], double(32 - b) / speed[1]});
  }
  CHECK(sweep.chunk_begin(1) >= 10);
  CHECK(sweep.chunk_begin(1) <= 11);
  // The moved boundary still gives every tile its drift and forces in order.
  const std::vector<Visits> v = sweep_once(sweep, list, 2);
  int wrong = 0;
  for (const Visits& t : v) wrong += t.drifted != 1 || t.forces != 1 || t.forces_before_neighbors_drifted;
  CHECK(wrong == 0);
  // A new list of the same size keeps the split; the chunk count back to equal chunks.
  sweep.plan(list);
  CHECK(sweep.chunk_begin(1) <= 11);
  CHECK(sweep.edge_tiles(4) >= 4);
  CHECK(sweep.chunk_begin(1) == 8);
}
