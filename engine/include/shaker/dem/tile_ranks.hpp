#pragma once
// One system over several processes (ranks): the soft-disk engine's tiles (tile_sweep.hpp)
// divided into contiguous runs, one per rank, as a thread's chunk is a run of tiles. What
// a tile computes depends on the tile alone and results are joined in tile order, so the
// trajectory is the same for any number of ranks, bit for bit, as it is for any number of
// threads.
//
// Rank r steps tiles [r T / R, (r + 1) T / R): equal runs of tiles are equal numbers of
// disks (a tile is 512 consecutive disks), and the disks are sorted by cell every few
// builds, so each rank's disks are a slab along x whatever the density there: the slab
// edges follow the phases, and a disk migrates when the sort moves it into another rank's
// run. Between builds a rank holds its own disks and, as ghosts, the tiles of the other
// ranks that lie within the list's cutoff of its own (from the tiles' extents along x at
// the build): after each drift it sends the ghosts its neighbours need and receives
// theirs, and its tiles whose rows reach a ghost take their forces then.
//
// At each build every rank receives every disk's position and velocity, so that the build
// (the reorder, the wall candidates, the adapted skin's counts) sees the whole state as
// one process does; each rank then lists only its own disks' rows. That costs 32 bytes a
// disk per build and every rank holds every disk's arrays: the cost model of
// docs/cluster.md counts it.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "shaker/dem/rank_transport.hpp"
#include "shaker/dem/tile_sweep.hpp"
#include "shaker/dem/tile_tally.hpp"
#include "shaker/state/box.hpp"
#include "shaker/state/particles.hpp"

namespace shaker {

class TileRanks {
 public:
  explicit TileRanks(RankTransport& transport) : t_(transport) {}

  RankTransport& transport() const { return t_; }
  int rank() const { return t_.rank(); }
  int size() const { return t_.size(); }
  bool lead() const { return t_.rank() == 0; }

  // Rank r's tiles of `tiles`: [first_tile(r), first_tile(r + 1)).
  std::size_t first_tile(int r, std::size_t tiles) const { return tiles * r / size(); }
  std::size_t own_first(std::size_t tiles) const { return first_tile(rank(), tiles); }
  std::size_t own_end(std::size_t tiles) const { return first_tile(rank() + 1, tiles); }

  // Every rank's disks of `values` (one array over every disk) to every rank.
  void all_gather(std::vector<double>& values, const TileSweep& sweep) {
    const std::size_t tiles = sweep.tiles();
    block_begin_.resize(size() + 1);
    for (int r = 0; r <= size(); ++r)
      block_begin_[r] = std::min(values.size(), sweep.first_disk(first_tile(r, tiles)));
    t_.all_gather_blocks(values, block_begin_);
  }

  // The ghosts of the list just built (or of a saved one): the tiles of the other ranks
  // within `reach` along x of one of this rank's tiles, at the positions of the build
  // (x_ref), and this rank's tiles each other rank needs. Every rank computes both from
  // the same positions, so what one sends is what the other expects.
  void plan(const TileSweep& sweep, const std::vector<double>& x_ref, const Box& box, double reach) {
    const std::size_t tiles = sweep.tiles();
    extents_.resize(tiles);
    for (std::size_t t = 0; t < tiles; ++t) extents_[t] = extent(sweep, t, x_ref, box);
    std::vector<std::vector<std::uint32_t>> send(size()), receive(size());
    const std::size_t first = own_first(tiles), end = own_end(tiles);
    std::vector<std::uint8_t> sent(end - first);
    for (int q = 0; q < size(); ++q) {
      if (q == rank()) continue;
      std::fill(sent.begin(), sent.end(), 0);
      for (std::size_t v = first_tile(q, tiles); v < first_tile(q + 1, tiles); ++v) {
        bool needed = false;
        for (std::size_t u = first; u < end; ++u)
          if (near(std::min(u, v), std::max(u, v), box.lx, reach)) {
            needed = true;
            sent[u - first] = 1;
          }
        if (needed) receive[q].push_back(static_cast<std::uint32_t>(v));
      }
      for (std::size_t u = first; u < end; ++u)
        if (sent[u - first]) send[q].push_back(static_cast<std::uint32_t>(u));
    }
    peers_.clear();
    send_tiles_.clear();
    receive_tiles_.clear();
    for (int q = 0; q < size(); ++q)
      if (!send[q].empty() || !receive[q].empty()) {
        peers_.push_back(q);
        send_tiles_.push_back(std::move(send[q]));
        receive_tiles_.push_back(std::move(receive[q]));
      }
  }

  // After a drift: the ghosts' positions and velocities, and what their walls moved them
  // (the pruned entries' bound reads it), from the ranks that own them.
  void share_ghosts(Particles& p, std::vector<TileTally>& tallies, const TileSweep& sweep) {
    if (peers_.empty()) return;
    send_.resize(peers_.size());
    receive_.resize(peers_.size());
    for (std::size_t k = 0; k < peers_.size(); ++k) {
      pack(send_[k], send_tiles_[k], p, tallies, sweep);
      receive_[k].resize(packed_size(receive_tiles_[k], sweep));
    }
    t_.exchange(peers_, send_, receive_);
    for (std::size_t k = 0; k < peers_.size(); ++k) unpack(receive_[k], receive_tiles_[k], p, tallies, sweep);
  }

  // The tiles this rank receives at each step, and the bytes it sends (for the benchmarks).
  std::size_t ghost_tiles() const {
    std::size_t n = 0;
    for (const auto& r : receive_tiles_) n += r.size();
    return n;
  }
  std::size_t ghost_bytes_sent(const TileSweep& sweep) const {
    std::size_t n = 0;
    for (const auto& s : send_tiles_) n += packed_size(s, sweep) * sizeof(double);
    return n;
  }
  std::size_t peers() const { return peers_.size(); }

 private:
  struct Extent {
    double lo = 0, hi = 0;  // along x, lo in [0, lx), hi >= lo (past lx where it wraps)
    bool whole = false;     // spread over half the box or more: near every tile
  };

  // Tile t's disks' extent along x, measured from its first disk's position with the
  // nearest image, so that a tile across the periodic seam is one interval.
  static Extent extent(const TileSweep& sweep, std::size_t t, const std::vector<double>& x, const Box& box) {
    const std::size_t b = sweep.first_disk(t), e = sweep.end_disk(t);
    if (b >= e) return {};
    const double x0 = x[b];
    double lo = 0, hi = 0;
    for (std::size_t i = b + 1; i < e; ++i) {
      double d = x[i] - x0;
      d -= box.lx * std::nearbyint(d / box.lx);
      lo = std::min(lo, d);
      hi = std::max(hi, d);
    }
    Extent out{.lo = x0 + lo, .hi = x0 + hi, .whole = hi - lo >= 0.5 * box.lx};
    const double shift = box.lx * std::floor(out.lo / box.lx);
    out.lo -= shift;
    out.hi -= shift;
    return out;
  }

  // Whether tiles a < b come within `reach` along x, across the seam too. Evaluated for
  // the ordered pair only, so that both ranks get the same answer to the last bit.
  bool near(std::size_t a, std::size_t b, double lx, double reach) const {
    const Extent &u = extents_[a], &v = extents_[b];
    if (u.whole || v.whole) return true;
    for (const double shift : {-lx, 0.0, lx})
      if (v.lo + shift <= u.hi + reach && u.lo <= v.hi + shift + reach) return true;
    return false;
  }

  static std::size_t packed_size(const std::vector<std::uint32_t>& tiles, const TileSweep& sweep) {
    std::size_t n = 0;
    for (const std::uint32_t t : tiles) n += 4 * (sweep.end_disk(t) - sweep.first_disk(t)) + 1;
    return n;
  }

  static void pack(std::vector<double>& out, const std::vector<std::uint32_t>& tiles, const Particles& p,
                   const std::vector<TileTally>& tallies, const TileSweep& sweep) {
    out.clear();
    for (const std::uint32_t t : tiles) {
      const std::size_t b = sweep.first_disk(t), e = sweep.end_disk(t);
      for (const auto* a : {&p.x, &p.y, &p.vx, &p.vy}) out.insert(out.end(), a->begin() + b, a->begin() + e);
      out.push_back(tallies[t].wall_move2);
    }
  }

  static void unpack(const std::vector<double>& in, const std::vector<std::uint32_t>& tiles, Particles& p,
                     std::vector<TileTally>& tallies, const TileSweep& sweep) {
    std::size_t k = 0;
    for (const std::uint32_t t : tiles) {
      const std::size_t b = sweep.first_disk(t), e = sweep.end_disk(t);
      for (auto* a : {&p.x, &p.y, &p.vx, &p.vy}) {
        std::copy(in.begin() + k, in.begin() + k + (e - b), a->begin() + b);
        k += e - b;
      }
      tallies[t].wall_move2 = in[k++];
    }
  }

  RankTransport& t_;
  std::vector<std::size_t> block_begin_;
  std::vector<Extent> extents_;
  std::vector<int> peers_;
  std::vector<std::vector<std::uint32_t>> send_tiles_, receive_tiles_;  // per peer, ascending
  std::vector<std::vector<double>> send_, receive_;
};

}  // namespace shaker
