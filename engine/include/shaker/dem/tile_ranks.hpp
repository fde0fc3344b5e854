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
// A build sees a rank's own disks and its ghosts only: each rank measures its tiles'
// extents, every rank receives all of them (24 bytes a tile), plans the ghosts, and
// receives theirs before it lists its own disks' rows. The adapted skin's pair density,
// a function of every disk, comes from every disk's cell (4 bytes a disk). The reorder
// by cell (every few builds), which moves disks between ranks, gives every rank every
// disk's position and velocity (32 bytes a disk) and sorts them all as one process does.
// Every rank holds every disk's arrays: the cost model of docs/cluster.md counts it.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <numeric>
#include <span>
#include <vector>

#include "shaker/dem/dem_state.hpp"
#include "shaker/dem/rank_transport.hpp"
#include "shaker/dem/tile_sweep.hpp"
#include "shaker/dem/tile_tally.hpp"
#include "shaker/neighbor/cell_grid.hpp"
#include "shaker/neighbor/pair_density.hpp"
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

  // The tiles of n disks, and tile t's disks [first_disk(t), end_disk(t, n)).
  static std::size_t tiles_of(std::size_t n) { return (n + TileSweep::disks_per_tile - 1) / TileSweep::disks_per_tile; }
  static std::size_t first_disk(std::size_t t) { return t * TileSweep::disks_per_tile; }
  static std::size_t end_disk(std::size_t t, std::size_t n) { return std::min(n, first_disk(t + 1)); }
  // This rank's disks of n.
  std::size_t own_first_disk(std::size_t n) const { return std::min(n, first_disk(own_first(tiles_of(n)))); }
  std::size_t own_end_disk(std::size_t n) const { return std::min(n, first_disk(own_end(tiles_of(n)))); }

  // Every rank's disks of `values` (one array over every disk) to every rank.
  template <class T>
  void all_gather(std::vector<T>& values) {
    const std::size_t n = values.size(), tiles = tiles_of(n);
    block_begin_.resize(size() + 1);
    for (int r = 0; r <= size(); ++r) block_begin_[r] = std::min(n, first_disk(first_tile(r, tiles)));
    t_.all_gather_blocks(std::span<T>(values), block_begin_);
  }

  // The tiles' extents along x at the positions x of a build: this rank's measured and
  // sent to every rank (`share_extents`), or every tile's measured here from positions
  // every rank holds alike (`measure_extents`: a saved state's). Either way every rank
  // has the same extents, to the bit, for plan().
  void share_extents(const std::vector<double>& x, const Box& box) {
    const std::size_t n = x.size(), tiles = tiles_of(n), first = own_first(tiles), end = own_end(tiles);
    std::vector<Extent> mine(end - first);
    for (std::size_t t = first; t < end; ++t) mine[t - first] = extent(t, x, box);
    const std::vector<std::byte> all = t_.all_gather_bytes(std::as_bytes(std::span(mine)));
    extents_.resize(tiles);
    std::memcpy(static_cast<void*>(extents_.data()), all.data(), std::min(all.size(), tiles * sizeof(Extent)));
  }
  void measure_extents(const std::vector<double>& x, const Box& box) {
    const std::size_t tiles = tiles_of(x.size());
    extents_.resize(tiles);
    for (std::size_t t = 0; t < tiles; ++t) extents_[t] = extent(t, x, box);
  }

  // The ghosts of a build, from the extents: the tiles of the other ranks within `reach`
  // along x of one of this rank's tiles, and this rank's tiles each other rank needs.
  // Every rank computes both from the same extents, so what one sends is what the other
  // expects.
  void plan(const Box& box, double reach) {
    const std::size_t tiles = extents_.size();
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
    // The tiles a build of this rank's rows sees: its own and its ghosts, ascending.
    present_.clear();
    for (const auto& r : receive_tiles_) present_.insert(present_.end(), r.begin(), r.end());
    for (std::size_t t = first; t < end; ++t) present_.push_back(static_cast<std::uint32_t>(t));
    std::sort(present_.begin(), present_.end());
  }

  // The tiles' tallies of a step (or a force pass) joined as one process joins them: the
  // sums by rank 0 alone, which receives every tile's and joins them in tile order (the
  // other ranks' sums are their own tiles': the ledger's sums are whole on rank 0), and
  // the largest and smallest values, on which the step decides, over every rank (exact,
  // in any order).
  TileTally joined(std::vector<TileTally>& tiles) {
    const std::size_t count = tiles.size(), first = own_first(count), end = own_end(count);
    const std::vector<std::byte> all = t_.gather_bytes(std::as_bytes(std::span(tiles.data() + first, end - first)));
    TileTally total;
    if (lead()) {
      std::memcpy(static_cast<void*>(tiles.data()), all.data(), all.size());
      total = shaker::joined(tiles);
    } else {
      for (std::size_t t = first; t < end; ++t) total.join(tiles[t]);
    }
    double largest[] = {total.fastest2,    total.wall_largest2, total.wall_move2,
                        total.wall_speed2, total.forced_next2,  -total.closest};
    t_.max(largest);
    total.fastest2 = largest[0];
    total.wall_largest2 = largest[1];
    total.wall_move2 = largest[2];
    total.wall_speed2 = largest[3];
    total.forced_next2 = largest[4];
    total.closest = -largest[5];
    return total;
  }

  // A state of this rank's rows (the list, its entries' flags and history) made the whole
  // system's on rank 0, rows rank by rank in rank order, as one process holds them (the
  // other ranks' is not to be saved). A state read back holds every row until the first
  // build, so this rank's entries are taken as a slice of its arrays.
  void gather_rows(DemState& s) {
    const std::size_t n = s.list.rows(), first = own_first_disk(n), end = own_end_disk(n);
    std::vector<std::uint32_t> lengths(end - first);
    for (std::size_t i = first; i < end; ++i) lengths[i - first] = s.list.offsets[i + 1] - s.list.offsets[i];
    const std::uint32_t m0 = s.list.offsets[first], m1 = s.list.offsets[end];
    auto gathered = [&](const auto& v) {
      using T = typename std::decay_t<decltype(v)>::value_type;
      const std::span<const T> mine = v.empty() ? std::span<const T>() : std::span<const T>(v.data() + m0, m1 - m0);
      const std::vector<std::byte> all = t_.gather_bytes(std::as_bytes(mine));
      std::decay_t<decltype(v)> out(all.size() / sizeof(T));
      std::memcpy(static_cast<void*>(out.data()), all.data(), all.size());
      return out;
    };
    s.contact_flags = gathered(s.contact_flags);
    for (auto& [name, column] : s.contact_history) column = gathered(column);
    s.list.neighbors = gathered(s.list.neighbors);
    const std::vector<std::byte> all = t_.gather_bytes(std::as_bytes(std::span(lengths)));
    if (!lead()) return;
    std::vector<std::uint32_t> all_lengths(all.size() / sizeof(std::uint32_t));
    std::memcpy(all_lengths.data(), all.data(), all.size());
    s.list.offsets.assign(n + 1, 0);
    for (std::size_t i = 0; i < all_lengths.size(); ++i) s.list.offsets[i + 1] = s.list.offsets[i] + all_lengths[i];
  }

  // The tiles a build of this rank's rows sees (its own and its ghosts), ascending.
  const std::vector<std::uint32_t>& present_tiles() const { return present_; }

  // The positions and velocities of the ghosts just planned, from their owners: what a
  // build sees of them.
  void share_ghosts(Particles& p) { exchange(p, nullptr); }

  // The pair density of every disk (neighbor/pair_density.hpp) at a build: each rank
  // sends its disks' cells on the grid of `cell_size`, and every rank sums them.
  double pair_density(const Particles& p, const Box& box, double cell_size) {
    const CellGrid grid(box, cell_size);
    const std::size_t n = p.size(), first = own_first_disk(n), end = own_end_disk(n);
    std::vector<std::uint32_t> cell(n);
    for (std::size_t i = first; i < end; ++i) cell[i] = static_cast<std::uint32_t>(grid.cell(p.x[i], p.y[i]));
    all_gather(cell);
    std::vector<std::uint32_t> start(grid.cells() + 1, 0);
    for (const std::uint32_t c : cell) ++start[c + 1];
    std::partial_sum(start.begin(), start.end(), start.begin());
    return pair_density_of_cells(grid, box, start);
  }

  // After a drift: the ghosts' positions and velocities, and what their walls moved them
  // (the pruned entries' bound reads it), from the ranks that own them.
  void share_ghosts(Particles& p, std::vector<TileTally>& tallies) { exchange(p, &tallies); }

  // The tiles this rank receives at each step, and the bytes it sends (for the benchmarks).
  std::size_t ghost_tiles() const {
    std::size_t n = 0;
    for (const auto& r : receive_tiles_) n += r.size();
    return n;
  }
  std::size_t ghost_bytes_sent(std::size_t n_disks) const {
    std::size_t n = 0;
    for (const auto& s : send_tiles_) n += packed_size(s, n_disks, true) * sizeof(double);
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
  static Extent extent(std::size_t t, const std::vector<double>& x, const Box& box) {
    const std::size_t b = first_disk(t), e = end_disk(t, x.size());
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

  // The ghosts' x, y, vx, vy (and with `tallies`, their tiles' wall_move2) from their
  // owners, to every peer at once.
  void exchange(Particles& p, std::vector<TileTally>* tallies) {
    if (peers_.empty()) return;
    send_.resize(peers_.size());
    receive_.resize(peers_.size());
    const std::size_t n = p.size();
    for (std::size_t k = 0; k < peers_.size(); ++k) {
      pack(send_[k], send_tiles_[k], p, tallies);
      receive_[k].resize(packed_size(receive_tiles_[k], n, tallies != nullptr));
    }
    t_.exchange(peers_, send_, receive_);
    for (std::size_t k = 0; k < peers_.size(); ++k) unpack(receive_[k], receive_tiles_[k], p, tallies);
  }

  static std::size_t packed_size(const std::vector<std::uint32_t>& tiles, std::size_t n, bool with_tallies) {
    std::size_t size = 0;
    for (const std::uint32_t t : tiles) size += 4 * (end_disk(t, n) - first_disk(t)) + (with_tallies ? 1 : 0);
    return size;
  }

  static void pack(std::vector<double>& out, const std::vector<std::uint32_t>& tiles, const Particles& p,
                   const std::vector<TileTally>* tallies) {
    out.clear();
    for (const std::uint32_t t : tiles) {
      const std::size_t b = first_disk(t), e = end_disk(t, p.size());
      for (const auto* a : {&p.x, &p.y, &p.vx, &p.vy}) out.insert(out.end(), a->begin() + b, a->begin() + e);
      if (tallies) out.push_back((*tallies)[t].wall_move2);
    }
  }

  static void unpack(const std::vector<double>& in, const std::vector<std::uint32_t>& tiles, Particles& p,
                     std::vector<TileTally>* tallies) {
    std::size_t k = 0;
    for (const std::uint32_t t : tiles) {
      const std::size_t b = first_disk(t), e = end_disk(t, p.size());
      for (auto* a : {&p.x, &p.y, &p.vx, &p.vy}) {
        std::copy(in.begin() + k, in.begin() + k + (e - b), a->begin() + b);
        k += e - b;
      }
      if (tallies) (*tallies)[t].wall_move2 = in[k++];
    }
  }

  RankTransport& t_;
  std::vector<std::size_t> block_begin_;
  std::vector<Extent> extents_;
  std::vector<int> peers_;
  std::vector<std::vector<std::uint32_t>> send_tiles_, receive_tiles_;  // per peer, ascending
  std::vector<std::uint32_t> present_;
  std::vector<std::vector<double>> send_, receive_;
};

}  // namespace shaker
