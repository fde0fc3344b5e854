#pragma once
// The order in which one step visits the disks: in tiles of consecutive indices, each tile
// drifted (and put through the walls) and, as soon as every tile its list rows reach has
// been drifted, given its contact forces. Disks are kept in cell order (columns of cells
// along x), so a tile's neighbors lie in the tile itself or the next and previous ones:
// a tile's data is still in cache when its forces are computed, and the step streams the
// particle arrays once instead of twice.
//
// With several threads each takes a contiguous run of tiles (a chunk), the same run at
// every step, so its disks stay in its core's cache: a drift on one core followed by a
// force pass on another would move every cache line between the cores at each step,
// which costs more than the work at the paper's sizes. The tiles whose rows reach into
// another chunk (at the chunk boundaries and across the periodic seam) get their forces
// at the end of their chunk once the tiles they reach have drifted: at once if they have,
// after a short wait if their chunk is running, else from the last chunk to drift, which
// finds every tile drifted (each such tile claimed once, through an atomic). A step is
// one parallel region (for_each_task, which ends with its last chunk: no thread sleeps in
// its join); on two cores far apart every fork and join costs microseconds. The
// chunks start equal; on the steps the caller times, each boundary moves by up to one
// tile towards the split that would let the chunks end together (cores do not run alike,
// and the work per tile varies with the density).
//
// What a tile computes depends on the tile alone, and results are joined in tile order,
// so the trajectory is the same for any number of chunks.
//
// A process that steps only a run of the tiles (one rank of several: tile_ranks.hpp)
// plans with that run: its tiles whose rows reach a tile outside it (a ghost, drifted by
// another rank) are left out of run(), and take their forces in run_deferred() once the
// ghosts have arrived.
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>

#include "shaker/neighbor/neighbor_list.hpp"
#include "shaker/sim/phase_timer.hpp"
#include "shaker/util/parallel.hpp"

namespace shaker {

class TileSweep {
 public:
  // ~50 kB of particle data and list entries at the paper's densities: several tiles of a
  // chunk fit a core's L2 cache.
  static constexpr std::size_t disks_per_tile = 512;
  // A thread per this many tiles at most (smaller systems use fewer threads): at N = 15360
  // (30 tiles) two threads ran ~1.5x one on a 2-core machine; at N = 1536 (3 tiles) one
  // thread runs it, as fast as two were.
  static constexpr std::size_t tiles_per_chunk = 8;

  std::size_t tiles() const { return reached_.size(); }
  // The tiles this process steps: [first_stepped(), end_stepped()), all of them alone.
  std::size_t first_stepped() const { return first_; }
  std::size_t end_stepped() const { return end_; }
  std::size_t stepped() const { return end_ - first_; }
  std::size_t first_disk(std::size_t tile) const { return tile * disks_per_tile; }
  std::size_t end_disk(std::size_t tile) const { return std::min(n_, (tile + 1) * disks_per_tile); }
  std::size_t tile_of(std::size_t disk) const { return disk / disks_per_tile; }
  // The tiles tile t's rows reach (itself included), ascending.
  const std::vector<std::uint32_t>& reached(std::size_t t) const { return reached_[t]; }

  // After each list build: the tiles each tile's rows reach (itself included), and the
  // tiles this process steps, [first, end) (past the last tile: to the last).
  void plan(const NeighborList& list, std::size_t first = 0, std::size_t end = SIZE_MAX) {
    n_ = list.rows();
    const std::size_t t_count = (n_ + disks_per_tile - 1) / disks_per_tile;
    end = std::min(end, t_count);
    first = std::min(first, end);
    reached_.resize(t_count);
    for_each_block(
        t_count,
        [&](std::size_t b, std::size_t e) {
          for (std::size_t t = b; t < e; ++t) {
            // Rows reach two or three tiles: a short list, searched only when the tile
            // changes from one entry to the next.
            std::vector<std::uint32_t>& reached = reached_[t];
            reached.assign(1, static_cast<std::uint32_t>(t));
            std::uint32_t last = reached[0];
            for (std::uint32_t m = list.offsets[first_disk(t)]; m < list.offsets[end_disk(t)]; ++m) {
              const auto j = static_cast<std::uint32_t>(tile_of(list.neighbors[m]));
              if (j == last) continue;
              last = j;
              if (std::find(reached.begin(), reached.end(), j) == reached.end()) reached.push_back(j);
            }
            std::sort(reached.begin(), reached.end());
          }
        },
        1, 64);
    if (first != first_ || end != end_) chunks_ = 0;  // a new size: the chunks start equal
    first_ = first;
    end_ = end;
    if (drifted_size_ != t_count) {
      drifted_in_ = std::make_unique<std::atomic<std::uint32_t>[]>(t_count);
      claimed_in_ = std::make_unique<std::atomic<std::uint32_t>[]>(t_count);
      drifted_size_ = t_count;
      clear_marks();
      sweep_id_ = 0;
    }
    ordered_ = false;
  }

  // The number of chunks for up to `threads` threads.
  std::size_t chunks_for(std::size_t threads) const {
    return std::clamp<std::size_t>(stepped() / tiles_per_chunk, 1, std::max<std::size_t>(threads, 1));
  }

  // drift(t) once for every tile, and forces(u) once for every tile, after drift(t) for
  // every tile its rows reach; in `chunks` chunks run as parallel tasks (one per thread).
  // `timed`: the chunks' busy times are measured and the chunks rebalanced.
  template <class Drift, class Forces>
  void run(std::size_t chunks, const Drift& drift, const Forces& forces, bool timed = false) {
    if (stepped() == 0) return;
    use_chunks(chunks);
    chunks = chunks_;
    if (!ordered_) order();
    timed = timed && chunks > 1;
    if (++sweep_id_ == 0) {  // 0 marks "never drifted": after 2^32 sweeps every mark starts again
      clear_marks();
      sweep_id_ = 1;
    }
    const std::uint32_t id = sweep_id_;
    // Chunks started, and those of them that have drifted all their tiles.
    std::atomic<std::size_t> started{0}, drifted{0};
    for_each_task(chunks, [&](std::size_t c) {
      const auto t0 = timed ? std::chrono::steady_clock::now() : std::chrono::steady_clock::time_point{};
      started.fetch_add(1, std::memory_order_acq_rel);
      std::uint32_t next = local_begin_[c];
      for (std::size_t t = chunk_begin(c); t < chunk_begin(c + 1); ++t) {
        drift(t);
        drifted_in_[t].store(id, std::memory_order_release);
        for (; next < local_begin_[c + 1] && last_reached(local_[next]) <= t; ++next) forces(local_[next]);
      }
      // The last chunk to drift finds every tile drifted: it gives the forces to every edge
      // tile not yet claimed, its own first, so that no tile is left to a second region.
      if (drifted.fetch_add(1, std::memory_order_acq_rel) + 1 == chunks) {
        for (std::uint32_t k = edge_begin_[c]; k < edge_begin_[c + 1]; ++k) forces_once(edge_[k], id, forces);
        for (const std::uint32_t u : edge_) forces_once(u, id, forces);
        if (timed) busy_[c] = seconds_since(t0);
        return;
      }
      // Another chunk is still drifting. The edge tiles that reach only drifted ones are
      // done here; for the rest, wait for the chunks already started, as their data is in
      // this core's cache (a chunk not started may be waiting for this very thread, and
      // the last chunk to drift takes whatever is left). The wait is left out of the
      // chunk's busy time, which measures its speed.
      std::size_t unready = 0;
      for (std::uint32_t k = edge_begin_[c]; k < edge_begin_[c + 1]; ++k) {
        const std::uint32_t u = edge_[k];
        if (ready(u, id))
          forces_once(u, id, forces);
        else
          ++unready;
      }
      double waited = 0;
      if (unready > 0) {
        const auto w0 = timed ? std::chrono::steady_clock::now() : std::chrono::steady_clock::time_point{};
        const std::size_t running = started.load(std::memory_order_acquire);
        if (spin_until([&] { return drifted.load(std::memory_order_acquire) >= running; }))
          for (std::uint32_t k = edge_begin_[c]; k < edge_begin_[c + 1]; ++k)
            if (ready(edge_[k], id)) forces_once(edge_[k], id, forces);
        if (timed) waited = seconds_since(w0);
      }
      if (timed) busy_[c] = seconds_since(t0) - waited;
    });
    if (timed) rebalance(busy_);
  }

  // forces(u) for the stepped tiles whose rows reach tiles outside them, left out of
  // run(): in parallel with `parallel`.
  template <class Forces>
  void run_deferred(bool parallel, const Forces& forces) {
    if (stepped() == 0) return;
    if (!ordered_) order();
    for_each_block(
        deferred_.size(),
        [&](std::size_t b, std::size_t e) {
          for (std::size_t k = b; k < e; ++k) forces(deferred_[k]);
        },
        1, parallel ? 1 : deferred_.size() + 1);
  }

  // Moves each boundary between chunks by at most one tile towards the split at which
  // chunks running at the speeds seen (tiles per busy second, smoothed over calls) would
  // end together.
  void rebalance(const std::vector<double>& busy_seconds) {
    const std::size_t chunks = chunks_;
    if (chunks < 2 || busy_seconds.size() != chunks) return;
    double total_speed = 0;
    for (std::size_t c = 0; c < chunks; ++c) {
      const double seen = (chunk_begin(c + 1) - chunk_begin(c)) / std::max(busy_seconds[c], 1e-12);
      speed_[c] = speed_[c] > 0 ? 0.75 * speed_[c] + 0.25 * seen : seen;
      total_speed += speed_[c];
    }
    double target = 0;
    bool moved = false;
    for (std::size_t c = 1; c < chunks; ++c) {
      target += stepped() * speed_[c - 1] / total_speed;
      std::uint32_t& boundary = bounds_[c];
      if (target > boundary + 1.0 && boundary + 1 < bounds_[c + 1]) {
        ++boundary;
        moved = true;
      } else if (target < boundary - 1.0 && boundary - 1 > bounds_[c - 1]) {
        --boundary;
        moved = true;
      }
    }
    if (moved) ordered_ = false;
  }

  std::size_t chunk_begin(std::size_t c) const { return bounds_[c]; }

  // The tiles whose rows reach another chunk's tiles (for the tests).
  std::size_t edge_tiles(std::size_t chunks) {
    use_chunks(chunks);
    if (!ordered_) order();
    return edge_.size();
  }

 private:
  std::uint32_t last_reached(std::size_t t) const { return reached_[t].back(); }

  // Every tile's drift and claim marks to "never".
  void clear_marks() {
    for (std::size_t t = 0; t < drifted_size_; ++t) {
      drifted_in_[t].store(0, std::memory_order_relaxed);
      claimed_in_[t].store(0, std::memory_order_relaxed);
    }
  }

  // forces(u) unless another chunk has claimed edge tile u in this sweep.
  template <class Forces>
  void forces_once(std::uint32_t u, std::uint32_t id, const Forces& forces) {
    if (claimed_in_[u].exchange(id, std::memory_order_acq_rel) != id) forces(u);
  }

  bool ready(std::uint32_t u, std::uint32_t id) const {
    return std::all_of(reached_[u].begin(), reached_[u].end(),
                       [&](std::uint32_t t) { return drifted_in_[t].load(std::memory_order_acquire) == id; });
  }

  // Equal chunks when the count changes.
  void use_chunks(std::size_t chunks) {
    chunks = std::clamp<std::size_t>(chunks, 1, std::max<std::size_t>(stepped(), 1));
    if (chunks == chunks_) return;
    chunks_ = chunks;
    bounds_.resize(chunks + 1);
    for (std::size_t c = 0; c <= chunks; ++c)
      bounds_[c] = static_cast<std::uint32_t>(first_ + c * stepped() / chunks);
    busy_.assign(chunks, 0);
    speed_.assign(chunks, 0);
    ordered_ = false;
  }

  // Per chunk, its tiles whose rows stay within it, by the last tile they need, and those
  // whose rows reach other chunks (its edge tiles); apart, those that reach tiles this
  // process does not step.
  void order() {
    ordered_ = true;
    local_.clear();
    edge_.clear();
    deferred_.clear();
    local_begin_.assign(1, 0);
    edge_begin_.assign(1, 0);
    for (std::size_t c = 0; c < chunks_; ++c) {
      const std::size_t first = local_.size();
      for (std::size_t t = chunk_begin(c); t < chunk_begin(c + 1); ++t) {
        if (reached_[t].front() < first_ || last_reached(t) >= end_)
          deferred_.push_back(static_cast<std::uint32_t>(t));
        else if (reached_[t].front() >= chunk_begin(c) && last_reached(t) < chunk_begin(c + 1))
          local_.push_back(static_cast<std::uint32_t>(t));
        else
          edge_.push_back(static_cast<std::uint32_t>(t));
      }
      std::stable_sort(local_.begin() + first, local_.end(),
                       [&](std::uint32_t a, std::uint32_t b) { return last_reached(a) < last_reached(b); });
      local_begin_.push_back(static_cast<std::uint32_t>(local_.size()));
      edge_begin_.push_back(static_cast<std::uint32_t>(edge_.size()));
    }
  }

  std::size_t n_ = 0;
  std::vector<std::vector<std::uint32_t>> reached_;  // per tile: the tiles its rows reach, sorted
  std::size_t chunks_ = 0;
  std::vector<std::uint32_t> bounds_;  // chunk c: tiles [bounds_[c], bounds_[c + 1])
  std::vector<double> busy_, speed_;   // per chunk: seconds of the last timed run, tiles per second
  bool ordered_ = false;               // local_ and edge_ are for the current bounds and plan
  std::vector<std::uint32_t> local_begin_, local_, edge_begin_, edge_, deferred_;
  std::size_t first_ = 0, end_ = 0;  // the tiles stepped here
  // The sweep each tile last drifted in, read by the other chunks' edge tiles, and the
  // sweep in which each edge tile was last claimed for its forces.
  std::unique_ptr<std::atomic<std::uint32_t>[]> drifted_in_, claimed_in_;
  std::size_t drifted_size_ = 0;
  std::uint32_t sweep_id_ = 0;
};

}  // namespace shaker
