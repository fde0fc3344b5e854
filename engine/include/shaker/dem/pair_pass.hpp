#pragma once
// The contact forces of one tile of the sweep (dem_engine.hpp), in two passes over its
// list entries. At the paper's densities under 1% of entries touch, so the first pass is a
// branch-free scan of every entry's distance (which also books contacts begun, as a change
// of the entry's touching flag), and the second computes forces for the touching entries
// only. Entries stay in row order: each disk sums its row's contacts in the order of its
// sorted row, and a pair listed once (both disks in the tile) adds its force to the other
// disk as its row is summed, so the order is the tile's, whatever the threads.
//
// Dissipated energy: the work of the non-conservative contact forces, summed per disk as
// -dt F_i^d . v_i(t) with the synchronized velocity. With v(t) (not v(t + dt/2)) this is
// exactly the damping's share of velocity Verlet's discrete work sum (trapezoidal work
// summed by parts), so the energy ledger closes to the spring's O(dt^2) error.
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <optional>
#include <type_traits>
#include <vector>

#include "shaker/contact/contact_law.hpp"
#include "shaker/dem/entry_state.hpp"
#include "shaker/dem/tile_sweep.hpp"
#include "shaker/dem/tile_tally.hpp"
#include "shaker/effects/body_force.hpp"
#include "shaker/neighbor/neighbor_list.hpp"
#include "shaker/neighbor/pruned_entries.hpp"
#include "shaker/sim/pair_needs.hpp"
#include "shaker/sim/phase_timer.hpp"
#include "shaker/state/box.hpp"
#include "shaker/state/particles.hpp"
#include "shaker/util/parallel.hpp"

namespace shaker {

// The elastic energy stored in the contacts of `list` (history: the law's per-entry state,
// nullptr for a law that keeps none).
template <AnyContactLaw Law>
double stored_energy(const Particles& p, const Box& box, const NeighborList& list, const Law& law,
                     const typename Law::History* history) {
  return reduce_blocks(
      p.size(), 0.0,
      [&](std::size_t b, std::size_t e, double acc) {
        for (std::size_t i = b; i < e; ++i)
          for (std::uint32_t m = list.offsets[i]; m < list.offsets[i + 1]; ++m) {
            const std::uint32_t j = list.neighbors[m];
            if (!(i < j)) continue;
            const double r2 = squared_distance(p, box, i, j);
            if constexpr (keeps_history<Law>) {
              if (!law.in_contact(history[m])) continue;
              const double contact = 1 + law.end_reach(history[m]);
              if (r2 < contact * contact) acc += law.potential_energy(std::sqrt(r2), history[m]);
            } else if (r2 < 1) {
              acc += law.potential_energy(std::sqrt(r2), NoHistory{});
            }
          }
        return acc;
      },
      [](double a, double b) { return a + b; });
}

// What a pass over every tile found (PairPass::all_tiles).
struct ForcePass {
  PairTally pairs;
  double closest = 1;
  double forced_next2 = 0;
};

template <AnyContactLaw Law, PairNeeds needs, BodyForceField BodyForce>
class PairPass {
 public:
  using Entries = EntryState<Law, needs.contacts>;
  using History = typename Law::History;
  static constexpr bool has_history = keeps_history<Law>;

  // What a tile's pass reads and writes besides its own arrays.
  struct Context {
    Particles& p;
    const NeighborList& list;
    Entries& entries;
    PrunedEntries& pruned;
    const TileSweep& sweep;
    std::vector<TileTally>& tiles;
    const Law& law;
    const BodyForce& body_force;
    Box box;
    double dt;
    bool first_step;  // v is then synchronized
  };

  // After each list build: the row of each entry, and arrays sized to the list.
  void plan(const NeighborList& list, const TileSweep& sweep, std::size_t disks) {
    const std::size_t tiles = sweep.tiles();
    if constexpr (!needs.contacts) touching_.resize(list.neighbors.size());
    forced_.resize(tiles);
    for (auto& f : forced_) f.clear();
    forced_now_.assign(disks, 0);
    if constexpr (needs.dissipation) {
      dissipative_fx_.assign(disks, 0.0);
      dissipative_fy_.assign(disks, 0.0);
    }
    // The row of each entry: each row's first entry marked with its disk, then a running
    // maximum down the entries (rows ascend). Branch-free, unlike a fill per row: at the
    // paper's density most rows hold 0-3 entries, and their lengths defeat the predictor.
    row_of_.resize(list.neighbors.size());
    for_each_block(
        tiles,
        [&](std::size_t b, std::size_t e) {
          const std::uint32_t* __restrict offsets = list.offsets.data();
          std::size_t i0 = sweep.first_disk(b), i1 = sweep.end_disk(e - 1);
          const std::uint32_t m0 = offsets[i0], m1 = offsets[i1];
          if (m0 == m1) return;
          while (offsets[i1 - 1] == m1) --i1;  // the empty rows at the end mark nothing
          std::uint32_t* __restrict row = row_of_.data();
          std::fill(row + m0, row + m1, 0u);
          for (std::size_t i = i0; i < i1; ++i) row[offsets[i]] = static_cast<std::uint32_t>(i);
          std::uint32_t disk = 0;
          for (std::uint32_t m = m0; m < m1; ++m) row[m] = disk = std::max(disk, row[m]);
        },
        1, 16);
  }

  // The disks of tile t given a contact force at the last pass: the drift kicks these.
  const std::vector<std::uint32_t>& forced(std::size_t t) const { return forced_[t]; }
  // A saved state's forces, which the first drift kicks.
  void note_forced(std::size_t t, std::uint32_t i) { forced_[t].push_back(i); }
  const std::vector<std::uint32_t>& row_of() const { return row_of_; }

  void tile(std::size_t t, const Context& c, bool timed) {
    using Clock = std::chrono::steady_clock;
    const Clock::time_point t0 = timed ? Clock::now() : Clock::time_point{};
    const std::uint32_t m0 = c.list.offsets[c.sweep.first_disk(t)], m1 = c.list.offsets[c.sweep.end_disk(t)];
    std::uint8_t* touching;
    if constexpr (needs.contacts)
      touching = c.entries.flags();
    else
      touching = touching_.data();
    TileTally& out = c.tiles[t];
    if (c.pruned.enabled()) {
      double wall_move2 = 0;
      for (const std::uint32_t u : c.sweep.reached(t)) wall_move2 = std::max(wall_move2, c.tiles[u].wall_move2);
      if (c.pruned.stale(t, std::sqrt(wall_move2))) {
        if (c.pruned.shell_now() > 0) prune(t, m0, m1, touching, c.pruned.shell_now(), c);
        c.pruned.pruned(t);
      }
    }
    if (c.pruned.enabled() && !c.pruned.scans_all(t)) {
      const auto& kept = c.pruned.entries(t);
      out.pairs.contacts_begun += scan<true>(0, static_cast<std::uint32_t>(kept.size()), kept.data(), touching, c);
    } else {
      out.pairs.contacts_begun += scan<false>(m0, m1, nullptr, touching, c);
    }
    // Only the disks that had a force need it cleared (all forces are zeroed at builds).
    std::vector<std::uint32_t>& forced = forced_[t];
    for (const std::uint32_t i : forced) {
      c.p.fx[i] = c.p.fy[i] = 0;
      forced_now_[i] = 0;
    }
    forced.clear();
    out.closest = add_forces(m0, m1, c.sweep.first_disk(t), c.sweep.end_disk(t), touching, forced, out.pairs, c);
    if (c.pruned.enabled()) {  // the next drift's speeds bound the pruned entries' moves
      for (const std::uint32_t i : forced) {
        const double vx = c.p.vx[i] + c.dt * c.p.fx[i], vy = c.p.vy[i] + c.dt * c.p.fy[i];
        out.forced_next2 = std::max(out.forced_next2, vx * vx + vy * vy);
      }
    }
    if (timed) out.force_seconds = seconds_since(t0);
  }

  // Every stepped tile's pass, outside a sweep (after a list build): in parallel over
  // pairs of tiles with `parallel`, in tile order, and joined in tile order.
  ForcePass all_tiles(const Context& c, bool parallel) {
    const std::size_t first = c.sweep.first_stepped(), tiles = c.sweep.stepped();
    for_each_block(
        tiles,
        [&](std::size_t b, std::size_t e) {
          for (std::size_t t = first + b; t < first + e; ++t) tile(t, c, false);
        },
        1, parallel ? 2 : tiles + 1);
    ForcePass pass;
    for (const TileTally& t : c.tiles) {
      pass.pairs += t.pairs;
      pass.closest = std::min(pass.closest, t.closest);
      pass.forced_next2 = std::max(pass.forced_next2, t.forced_next2);
    }
    return pass;
  }

  std::size_t bytes() const {
    auto b = [](const auto& v) { return v.capacity() * sizeof(v[0]); };
    std::size_t total = b(row_of_) + b(forced_now_) + b(dissipative_fx_) + b(dissipative_fy_);
    for (const auto& f : forced_) total += b(f);
    if constexpr (!needs.contacts) total += b(touching_);
    return total;
  }

 private:
  // Tile t's entries in [m0, m1) closer than 1 + the law's largest reach + shell become
  // the ones it scans (pruned_entries.hpp). The others are marked not touching, as their
  // scan would mark them, and a contact of theirs has ended; a contact is touching, so
  // only the few touching ones need it.
  void prune(std::size_t t, std::uint32_t m0, std::uint32_t m1, std::uint8_t* __restrict touching, double shell,
             const Context& c) {
    const double* __restrict x = c.p.x.data();
    const double* __restrict y = c.p.y.data();
    const std::uint32_t* __restrict row = row_of_.data();
    const std::uint32_t* __restrict col = c.list.neighbors.data();
    History* history = c.entries.history();
    const Box box = c.box;
    const double within = 1 + c.law.largest_reach() + shell, within2 = within * within;
    auto& kept = c.pruned.entries(t);
    kept.resize(m1 - m0);
    std::uint32_t* __restrict into = kept.data();
    std::uint32_t count = 0;
    for (std::uint32_t m = m0; m < m1; ++m) {
      const std::uint32_t i = row[m], j = col[m];
      const auto [dx, dy] = box.separation(x[i] - x[j], y[i] - y[j]);
      const bool keep = dx * dx + dy * dy < within2;
      into[count] = m;
      count += keep;
      if (!keep && touching[m]) [[unlikely]] {
        touching[m] = 0;
        if constexpr (has_history) history[m] = History{};
      }
    }
    kept.resize(count);
  }

  // touching[m] = (entry m overlaps); returns the contacts begun (i < j, was not touching).
  // For a law with history, touching[m] = (entry m may be in contact): within its reach if
  // it is in contact (else the contact has ended), or within the law's bound on where its
  // approach could begin one if it is not; those contacts are begun in add_forces. The
  // bound takes closing = -(v_i - v_j) . (x_i - x_j), which needs no square root. Most
  // entries within the largest reach approach slowly, so this leaves few to look at closely.
  // The entries scanned: [k0, k1) itself, or `listed`: those that listed[k0, k1) names.
  template <bool listed>
  std::uint64_t scan(std::uint32_t k0, std::uint32_t k1, const std::uint32_t* __restrict entries,
                     std::uint8_t* __restrict touching, const Context& c) {
    const double* __restrict x = c.p.x.data();
    const double* __restrict y = c.p.y.data();
    const double* __restrict vx = c.p.vx.data();
    const double* __restrict vy = c.p.vy.data();
    const std::uint32_t* __restrict row = row_of_.data();
    const std::uint32_t* __restrict col = c.list.neighbors.data();
    History* __restrict history = c.entries.history();
    const Box box = c.box;
    const Law law = c.law;
    std::uint64_t begun = 0;
    for (std::uint32_t k = k0; k < k1; ++k) {
      const std::uint32_t m = listed ? entries[k] : k;
      const std::uint32_t i = row[m], j = col[m];
      const auto [dx, dy] = box.separation(x[i] - x[j], y[i] - y[j]);
      const double d2 = dx * dx + dy * dy;
      if constexpr (has_history) {
        // Under 1% of entries are in contact: the branches on it are predictable, one on
        // `now` would not be.
        const double closing = -((vx[i] - vx[j]) * dx + (vy[i] - vy[j]) * dy);
        const bool in_contact = law.in_contact(history[m]);
        const double r = in_contact ? law.end_reach(history[m]) : law.begin_bound(closing);
        const std::uint8_t now = d2 < (1 + r) * (1 + r);
        touching[m] = now;
        if (in_contact && !now) [[unlikely]]
          history[m] = History{};
      } else {
        const std::uint8_t now = d2 < 1;
        if constexpr (needs.contacts) begun += now & (touching[m] ^ 1) & (i < j);
        touching[m] = now;
      }
    }
    return begun;
  }

  // Forces of the touching entries in [m0, m1) (tile [tile_begin, tile_end)'s rows), disk by
  // disk, and of a pair listed once on its other disk too; every disk with a force is
  // listed once in `forced`. Returns the smallest distance between centres among them (1
  // if none touch), for the watchdog. For a law with history an entry's contact begins when
  // the law says so, and keeps its state until it is out of its reach again; where a pair
  // is in both rows, both entries see the same bits (the separation and the velocity
  // difference change sign exactly), so they agree on it.
  double add_forces(std::uint32_t m0, std::uint32_t m1, std::size_t tile_begin, std::size_t tile_end,
                    const std::uint8_t* touching, std::vector<std::uint32_t>& forced, PairTally& acc,
                    const Context& c) {
    double closest = 1;
    const double dt = c.dt;
    const Law law = c.law;
    const Box box = c.box;
    Particles& p = c.p;
    History* history = c.entries.history();
    const std::vector<std::uint32_t>& offsets = c.list.offsets;
    const std::vector<std::uint32_t>& neighbors = c.list.neighbors;
    auto mark = [&](std::uint32_t k) {
      if (!forced_now_[k]) {
        forced_now_[k] = 1;
        forced.push_back(k);
      }
    };
    std::uint32_t m = m0;
    while (true) {
      const void* next = m < m1 ? std::memchr(touching + m, 1, m1 - m) : nullptr;
      if (!next) break;
      m = static_cast<std::uint32_t>(static_cast<const std::uint8_t*>(next) - touching);
      const std::uint32_t i = row_of_[m];
      mark(i);
      const std::uint32_t row_end = offsets[i + 1];
      double fx = 0, fy = 0, fdx = 0, fdy = 0;
      for (; m < row_end; ++m) {
        if (!touching[m]) continue;
        const std::uint32_t j = neighbors[m];
        const auto [dx, dy] = box.separation(p.x[i] - p.x[j], p.y[i] - p.y[j]);
        const double r = std::sqrt(dx * dx + dy * dy);
        closest = std::min(closest, r);
        const double nx = dx / r, ny = dy / r;
        const double approach = -((p.vx[i] - p.vx[j]) * nx + (p.vy[i] - p.vy[j]) * ny);
        ContactForce f;
        if constexpr (has_history) {
          History& h = history[m];
          if (!law.in_contact(h)) {
            const std::optional<History> begun = law.begin({r, approach, p.vx[i] - p.vx[j], p.vy[i] - p.vy[j], dt});
            if (!begun) continue;
            h = *begun;
            if constexpr (needs.contacts) acc.contacts_begun += i < j;
          } else if (!(r < 1 + law.end_reach(h))) {
            h = History{};
            continue;
          }
          f = law.force(r, approach, h);
        } else {
          f = law.force(r, approach, NoHistory{});
        }
        const double px = f.normal_force * nx, py = f.normal_force * ny;
        fx += px;
        fy += py;
        // The pair's only entry (both disks in this tile): j's force too.
        const bool once = j >= tile_begin && j < tile_end;
        if (once) {
          mark(j);
          p.fx[j] -= px;
          p.fy[j] -= py;
        }
        if constexpr (needs.dissipation) {
          const double qx = f.dissipative_force * nx, qy = f.dissipative_force * ny;
          fdx += qx;
          fdy += qy;
          if (once) {
            dissipative_fx_[j] -= qx;
            dissipative_fy_[j] -= qy;
          }
        }
        if constexpr (needs.virial) {
          if (i < j) {
            acc.virial_xx_time_integral += dx * px * dt;
            acc.virial_yy_time_integral += dy * py * dt;
          }
        }
      }
      p.fx[i] += fx;
      p.fy[i] += fy;
      if constexpr (needs.dissipation) {
        dissipative_fx_[i] += fdx;
        dissipative_fy_[i] += fdy;
      }
    }
    // Each disk's dissipation once its force is whole: j's comes from rows before and after.
    if constexpr (needs.dissipation) {
      const double h = c.first_step ? 0.0 : 0.5 * dt;
      for (const std::uint32_t k : forced) {
        double vx = p.vx[k] + h * p.fx[k], vy = p.vy[k] + h * p.fy[k];
        if constexpr (has_body_force<BodyForce>) {
          vx += h * c.body_force.gx;
          vy += h * c.body_force.gy;
        }
        acc.dissipated_energy -= dt * (dissipative_fx_[k] * vx + dissipative_fy_[k] * vy);
        dissipative_fx_[k] = dissipative_fy_[k] = 0;
      }
    }
    return closest;
  }

  std::vector<std::uint32_t> row_of_;                // the disk whose row holds each list entry
  std::vector<std::vector<std::uint32_t>> forced_;  // per tile: disks given a force
  // Which entries touch now: the contact flags themselves when collisions are counted.
  [[no_unique_address]] std::conditional_t<needs.contacts, NoEntryArray, std::vector<std::uint8_t>> touching_;
  // Per disk: whether it is in its tile's forced_ list this pass (a pair listed once gives
  // a force to a disk from another's row), and its contact forces' dissipative part, summed
  // until its force is whole (needs.dissipation).
  std::vector<std::uint8_t> forced_now_;
  std::vector<double> dissipative_fx_, dissipative_fy_;
};

}  // namespace shaker
