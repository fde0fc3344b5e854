#pragma once
// The time-stepped soft-disk engine. One step, tile by tile (tile_sweep.hpp):
//   1. kick + drift              v += dt f for the disks with a contact force; over all
//                                disks (v += dt g;) x += dt v and the largest |v| (the
//                                first kick is dt / 2)
//   2. walls                     only the disks listed near each wall at the last build
//   3. forces                    once the tiles a tile's rows reach have drifted: a distance
//                                scan of its list entries, then forces and pair tallies of
//                                touching entries (with hard-disk matching, of the entries
//                                within the largest reach, each in contact once inside its own)
//   4. neighbor list             rebuilt when a disk has moved more than skin / 2 since
//                                the last build (checked exactly only when a bound from
//                                the largest speeds says it may have); the forces are then
//                                computed again on the new list
// Velocities are stored at half steps (velocity Verlet in its kick-drift-kick form with the
// two half kicks merged); synchronized_velocities() gives v(t).
//
// The forces of step 3 use the list of the last build. Where the step then finds that a
// disk has moved more than skin / 2, the list is rebuilt and the forces computed anew, with
// the same result as had the list been rebuilt before step 3: the first pass kept the
// contact flags of the old list's entries up to date (a contact begun is counted once, by
// whichever pass first sees it), and its forces and tallies are replaced.
//
// The contact law, the walls and the body force are the engine's physics, given as values
// whose types are template parameters, as are the pair tallies: what a scene leaves out is
// not compiled in and holds no state. DemSettings holds the numerics.
#include <algorithm>
#include <bit>
#include <chrono>
#include <cmath>
#include <concepts>
#include <cstring>
#include <numeric>
#include <sstream>
#include <span>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include "shaker/contact/contact_law.hpp"
#include "shaker/dem/dem_settings.hpp"
#include "shaker/dem/dem_state.hpp"
#include "shaker/dem/tile_sweep.hpp"
#include "shaker/effects/body_force.hpp"
#include "shaker/neighbor/adaptive_skin.hpp"
#include "shaker/neighbor/once_within_tiles.hpp"
#include "shaker/neighbor/neighbor_list.hpp"
#include "shaker/neighbor/pair_density.hpp"
#include "shaker/neighbor/pruned_entries.hpp"
#include "shaker/sim/ledger.hpp"
#include "shaker/sim/pair_needs.hpp"
#include "shaker/sim/phase_timer.hpp"
#include "shaker/sim/watchdog.hpp"
#include "shaker/state/box.hpp"
#include "shaker/state/particles.hpp"
#include "shaker/util/parallel.hpp"
#include "shaker/walls/horizontal_wall.hpp"

namespace shaker {

struct Empty {};

// Disks by tile of the sweep: those of tile t are disks[tile_start[t], tile_start[t + 1]),
// with their positions at the list build beside them (read where the disks' own are in
// cache, the reference arrays are not).
struct TiledDisks {
  std::vector<std::uint32_t> disks, tile_start;
  std::vector<double> x_ref, y_ref;
  std::vector<double> y_before;  // scratch of the walls: each disk's y before the step's drift
  std::span<const std::uint32_t> of_tile(std::size_t t) const {
    return std::span(disks).subspan(tile_start[t], tile_start[t + 1] - tile_start[t]);
  }
};

template <ContactLaw Law, DemWall BottomWall, DemWall TopWall, BodyForceField BodyForce, PairNeeds needs>
class DemEngine {
 public:
  DemEngine(const DemSettings& settings, Law law, Particles initial, BottomWall bottom = {}, TopWall top = {},
            BodyForce body_force = {})
      : s_(settings), law_(law), p_(std::move(initial)), bottom_(bottom), top_(top), body_force_(body_force),
        pruned_(settings.prune_shell) {
    check_settings();
    rebuild();
    ledger_.pairs += compute_forces().pairs;
  }

  // Continues from a saved state (same settings and walls as the run that saved it).
  DemEngine(const DemSettings& settings, Law law, DemState saved, BottomWall bottom = {}, TopWall top = {},
            BodyForce body_force = {})
      : s_(settings), law_(law), p_(std::move(saved.particles)), bottom_(bottom), top_(top),
        body_force_(body_force), pruned_(settings.prune_shell),
        ledger_(saved.ledger), first_step_(saved.first_step), displacement_bound_(saved.displacement_bound),
        last_build_step_(saved.last_build_step), entries_within_base_(saved.entries_within_base),
        entries_within_mid_(saved.entries_within_mid), list_(std::move(saved.list)),
        x_ref_(std::move(saved.x_ref)), y_ref_(std::move(saved.y_ref)) {
    // An adapted skin is the saved list's.
    if (s_.adapt_skin) s_.skin = saved_list_skin(saved.skin, list_.cutoff, s_.contact_reach);
    check_settings();
    if (list_.rows() != p_.size() || x_ref_.size() != p_.size() || y_ref_.size() != p_.size())
      throw std::invalid_argument("saved engine state is inconsistent");
    if constexpr (needs.contacts) {
      if (saved.contact_flags.size() != list_.neighbors.size())
        throw std::invalid_argument("saved engine state lacks contact flags");
      contact_flags_ = std::move(saved.contact_flags);
    }
    if (law_.matches_hard_disks()) {
      if (saved.contact_reach.size() != list_.neighbors.size())
        throw std::invalid_argument("saved engine state lacks the contacts' reaches (saved without hard-disk matching)");
      if (saved.contact_damping_scale.size() != list_.neighbors.size())
        throw std::invalid_argument("saved engine state lacks the contacts' damping scales");
      reach_ = std::move(saved.contact_reach);
      damping_scale_ = std::move(saved.contact_damping_scale);
    } else if (!saved.contact_reach.empty() || !saved.contact_damping_scale.empty()) {
      throw std::invalid_argument("saved engine state has contact reaches: it was saved with hard-disk matching");
    }
    // A state saves its list as the engine holds it; one saved with every pair twice (an
    // older build) is brought to the same form, its entries' state with it.
    std::vector<std::uint32_t> kept_from;
    note_full_entries(list_once_within_tiles(list_, TileSweep::disks_per_tile, &kept_from));
    auto keep = [&](auto& values) {
      for (std::size_t m = 0; m < kept_from.size(); ++m) values[m] = values[kept_from[m]];
      values.resize(kept_from.size());
    };
    if constexpr (needs.contacts) keep(contact_flags_);
    if (law_.matches_hard_disks()) {
      keep(reach_);
      keep(damping_scale_);
    }
    select_from_list();
    // A function of the positions at the build, which the state holds: counted again.
    if (s_.adapt_skin) pair_density_ = pair_density(x_ref_, y_ref_, s_.box, list_.cutoff);
    for (std::uint32_t i = 0; i < p_.size(); ++i)
      if (p_.fx[i] != 0 || p_.fy[i] != 0) forced_[sweep_.tile_of(i)].push_back(i);
  }

  DemState state() const {
    DemState s{.particles = p_,
               .x_ref = x_ref_,
               .y_ref = y_ref_,
               .list = list_,
               .contact_flags = {},
               .contact_reach = reach_,
               .contact_damping_scale = damping_scale_,
               .ledger = ledger_,
               .first_step = first_step_,
               .displacement_bound = displacement_bound_,
               .skin = s_.skin,
               .last_build_step = last_build_step_,
               .entries_within_base = entries_within_base_,
               .entries_within_mid = entries_within_mid_};
    if constexpr (needs.contacts) s.contact_flags = contact_flags_;
    return s;
  }

  // Advances by `n` steps.
  void run(std::uint64_t n) {
    for (std::uint64_t k = 0; k < n; ++k) step();
  }

  // Advances to the first step at or after time t (the run loop's interface, shared with
  // the event-driven engine, which stops at t exactly). A t within 1e-6 dt past a step
  // counts as that step, so that times on a grid of multiples of dt, which carry round-off
  // from the division, are not pushed one step on.
  void advance_to(double t) {
    const double steps = t / s_.dt;
    if (!(steps < 9e15))  // also refuses NaN; 9e15 < 2^53: step counts stay exact in a double
      throw std::invalid_argument("advance_to(" + std::to_string(t) + "): not a finite time within 9e15 steps");
    const auto target = static_cast<std::uint64_t>(std::max(0.0, std::ceil(steps - 1e-6)));
    if (target > ledger_.steps) run(target - ledger_.steps);
  }

  void step() {
    const double half_skin = 0.5 * s_.skin;
    const std::uint64_t step_number = ledger_.steps + 1;
    const double step_time = step_number * s_.dt;
    const double kick = first_step_ ? 0.5 * s_.dt : s_.dt;
    // From here v is half a step behind x, as the sweep's forces take it (the synchronized
    // velocity of their dissipated energy).
    first_step_ = false;
    pruned_.begin_step(s_.dt, 1 + law_.reach_limit, s_.cutoff());
    const Clock::time_point sweep_start = Clock::now();
    const bool timed = step_number % timed_every == 0;
    if (law_.matches_hard_disks())
      sweep<true>(kick, step_number, step_time, timed);
    else
      sweep<false>(kick, step_number, step_time, timed);
    TileTally done = sweep_totals();
    account_sweep(sweep_start, timed);

    const double fastest = std::sqrt(done.fastest2);
    if (!std::isfinite(fastest)) throw_non_finite(p_, p_.vx, p_.vy, watchdog_where(step_number, time()));
    // Two disks each moving (1 - overlap_limit) / 2 per step close by 1 - overlap_limit:
    // beyond that a pair can go from apart to past the limit, or through each other,
    // between two looks of the overlap check.
    if (s_.dt * fastest > 0.5 * (1 - s_.overlap_limit)) throw_too_fast(fastest);
    // Inflated by far more than the round-off of x += dt v, so that it stays a bound.
    displacement_bound_ += s_.dt * fastest * (1 + 1e-9);
    ledger_.steps = step_number;
    ledger_.time = step_time;
    add_wall_tallies(done);
    displacement_bound_ = std::max(displacement_bound_, std::sqrt(done.wall_largest2));
    if (displacement_bound_ > half_skin) {
      {
        ScopedTimer t(times_.integrate, chunks_now_);
        displacement_bound_ = largest_displacement();
      }
      if (displacement_bound_ > s_.skin)
        throw std::runtime_error("a disk moved farther than the skin (" + std::to_string(s_.skin) +
                                 ") since the last neighbor build: the time step is too large for the speeds present");
    }
    if (displacement_bound_ > half_skin) {
      {
        ScopedTimer t(times_.neighbors, chunks_now_);
        rebuild();
      }
      ForcePass again;
      {
        ScopedTimer t(times_.forces, chunks_now_);
        again = compute_forces();
      }
      const std::uint64_t begun_in_sweep = done.pairs.contacts_begun;
      done.pairs = again.pairs;
      done.pairs.contacts_begun += begun_in_sweep;
      done.closest = again.closest;
      done.forced_next2 = again.forced_next2;
    }
    double body_speed = 0;
    if constexpr (has_body_force<BodyForce>) body_speed = s_.dt * std::hypot(body_force_.gx, body_force_.gy);
    pruned_.end_step(std::sqrt(done.wall_move2), std::max({done.fastest2, done.wall_speed2, done.forced_next2}),
                     body_speed);
    ledger_.pairs += done.pairs;
    if (1 - done.closest > s_.overlap_limit) throw_overlap();
  }

  // v(t) = v(t - dt/2) + dt/2 f(t)/m (+ g dt/2): the velocities at the current time.
  void synchronized_velocities(std::vector<double>& vx, std::vector<double>& vy) const {
    const std::size_t n = p_.size();
    vx.resize(n);
    vy.resize(n);
    const double h = first_step_ ? 0.0 : 0.5 * s_.dt;  // before the first step v is synchronized
    for_each_block(n, [&](std::size_t b, std::size_t e) {
      for (std::size_t i = b; i < e; ++i) {
        vx[i] = p_.vx[i] + h * p_.fx[i];
        vy[i] = p_.vy[i] + h * p_.fy[i];
        if constexpr (has_body_force<BodyForce>) {
          vx[i] += h * body_force_.gx;
          vy[i] += h * body_force_.gy;
        }
      }
    });
  }

  // Elastic energy stored in the current overlaps.
  double potential_energy() const {
    return reduce_blocks(
        p_.size(), 0.0,
        [&](std::size_t b, std::size_t e, double acc) {
          for (std::size_t i = b; i < e; ++i)
            for (std::uint32_t m = list_.offsets[i]; m < list_.offsets[i + 1]; ++m) {
              const std::uint32_t j = list_.neighbors[m];
              const double r2 = squared_distance(p_, s_.box, i, j);
              const double contact = reach_.empty() ? 1 : 1 + reach_[m];  // reach -1: not in contact
              if (i < j && r2 < contact * contact) acc += law_.potential_energy(contact - std::sqrt(r2));
            }
          return acc;
        },
        [](double a, double b) { return a + b; });
  }

  // Bytes held by the engine's arrays (capacities), for the benchmarks' memory per disk.
  std::size_t memory_bytes() const {
    auto bytes = [](const auto& v) { return v.capacity() * sizeof(v[0]); };
    auto list_bytes = [&](const NeighborList& l) { return bytes(l.offsets) + bytes(l.neighbors); };
    std::size_t total = bytes(p_.x) + bytes(p_.y) + bytes(p_.vx) + bytes(p_.vy) + bytes(p_.fx) + bytes(p_.fy) +
                        bytes(p_.id) + list_bytes(list_) + bytes(x_ref_) + bytes(y_ref_) + bytes(row_of_) +
                        bytes(reach_) + bytes(old_reach_) + bytes(damping_scale_) + bytes(old_damping_scale_);
    for (const auto& f : forced_) total += bytes(f);
    total += pruned_.bytes();
    if constexpr (!needs.contacts) total += bytes(touching_);
    if (carries_entries()) total += list_bytes(old_list_) + bytes(carried_);
    total += bytes(forced_now_) + bytes(dissipative_fx_) + bytes(dissipative_fy_);
    if constexpr (needs.contacts) total += bytes(contact_flags_) + bytes(old_contact_flags_);
    auto candidate_bytes = [&](const TiledDisks& c) {
      return bytes(c.disks) + bytes(c.tile_start) + bytes(c.x_ref) + bytes(c.y_ref) + bytes(c.y_before);
    };
    if constexpr (is_wall<BottomWall>) total += candidate_bytes(bottom_candidates_);
    if constexpr (is_wall<TopWall>) total += candidate_bytes(top_candidates_);
    return total;
  }

  // What the adapted skin weighs at the next build: per disk, what the present list held
  // within the base and in the two halves of its shell, and the wall candidates, when it
  // was built (the counts are taken with adapt_skin only), and the steps since.
  AdaptiveSkin::Build skin_build() const {
    const double n = static_cast<double>(std::max<std::size_t>(p_.size(), 1));
    return {.skin = s_.skin,
            .steps = ledger_.steps - last_build_step_,
            .base = 1 + s_.contact_reach,
            .entries_inside = static_cast<double>(entries_within_base_) / n,
            .entries_inner_shell = static_cast<double>(entries_within_mid_ - entries_within_base_) / n,
            .entries_outer_shell = static_cast<double>(full_entries_ - entries_within_mid_) / n,
            .pair_density = pair_density_,
            .prune_shell = s_.prune_shell,
            .scanned_share = full_entries_ > 0 ? static_cast<double>(list_.neighbors.size()) / full_entries_ : 1,
            .walls_inner = static_cast<double>(wall_candidates_inner_) / n,
            .walls_outer = static_cast<double>(wall_candidates_ - wall_candidates_inner_) / n};
  }

  const Particles& particles() const { return p_; }
  const Ledger& ledger() const { return ledger_; }
  const PhaseTimes& phase_times() const { return times_; }
  const PrunedEntries& pruned_entries() const { return pruned_; }
  const NeighborList& neighbor_list() const { return list_; }
  const DemSettings& settings() const { return s_; }
  const Law& law() const { return law_; }
  double time() const { return ledger_.time; }
  std::uint64_t steps() const { return ledger_.steps; }

 private:
  // What one tile of a step's sweep found; joined in tile order. A cache line of its own:
  // the tile's thread writes it, and a neighbouring tile may be another thread's.
  struct alignas(64) TileTally {
    double fastest2 = 0;       // the largest |v|^2 after the kick
    double wall_largest2 = 0;  // the largest squared displacement since the build of a disk near a wall
    WallTally bottom, top;
    PairTally pairs;
    double closest = 1;  // the smallest distance between centres of touching entries (1 if none)
    // For the pruned entries' bound (pruned_entries.hpp): the largest squared distance a
    // disk near a wall moved in the step (drift and wall together), the largest |v|^2 of
    // those disks after the walls, and of v + dt f of the disks given a force (the
    // velocity their next drift takes).
    double wall_move2 = 0, wall_speed2 = 0, forced_next2 = 0;
    double body_force_work = 0;  // g . (the tile's displacement in the step), drift and walls
    double drift_seconds = 0, wall_seconds = 0, force_seconds = 0;  // on timed steps

    void join(const TileTally& o) {
      fastest2 = std::max(fastest2, o.fastest2);
      wall_largest2 = std::max(wall_largest2, o.wall_largest2);
      bottom += o.bottom;
      top += o.top;
      pairs += o.pairs;
      closest = std::min(closest, o.closest);
      wall_move2 = std::max(wall_move2, o.wall_move2);
      wall_speed2 = std::max(wall_speed2, o.wall_speed2);
      forced_next2 = std::max(forced_next2, o.forced_next2);
      body_force_work += o.body_force_work;
      drift_seconds += o.drift_seconds;
      wall_seconds += o.wall_seconds;
      force_seconds += o.force_seconds;
    }
  };

  // The phase split is clocked on one step in this many (the clock costs ~1% if read
  // around every tile of every step), and scaled up.
  static constexpr std::uint64_t timed_every = 16;
  using Clock = std::chrono::steady_clock;
  static double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

  std::size_t chunks() const { return sweep_.chunks_for(available_threads()); }

  // One pass over the tiles: kick, drift and walls, then the forces on the current list.
  template <bool matched>
  void sweep(double kick, std::uint64_t step_number, double step_time, bool timed) {
    // Each tile's tally is cleared by the thread that drifts it: cleared here, on the
    // calling thread, every tally would move between the cores' caches at every step.
    if (tiles_.size() != sweep_.tiles()) tiles_.resize(sweep_.tiles());
    chunks_now_ = chunks();
    sweep_.run(
        chunks_now_, [&](std::size_t t) { drift_tile(t, kick, step_number, step_time, timed); },
        [&](std::size_t t) { forces_tile<matched>(t, timed); }, timed);
  }

  TileTally sweep_totals() const {
    TileTally total;
    for (const TileTally& t : tiles_) total.join(t);
    return total;
  }

  // Books the sampled phase split (thread-seconds: the chunks' busy time, and the time
  // they waited for each other).
  void account_sweep(Clock::time_point start, bool timed) {
    if (!timed) return;
    const double wall = seconds_since(start);
    double drift = 0, walls = 0, forces = 0;
    for (const TileTally& t : tiles_) drift += t.drift_seconds, walls += t.wall_seconds, forces += t.force_seconds;
    times_.integrate += timed_every * drift;
    times_.walls += timed_every * walls;
    times_.forces += timed_every * forces;
    times_.idle += timed_every * std::max(0.0, chunks_now_ * wall - drift - walls - forces);
  }

  void add_wall_tallies(const TileTally& done) {
    ledger_.bottom_wall_hits += done.bottom.hits;
    ledger_.bottom_wall_injected += done.bottom.injected_energy;
    ledger_.bottom_wall_impulse += done.bottom.impulse;
    ledger_.top_wall_hits += done.top.hits;
    ledger_.top_wall_injected += done.top.injected_energy;
    ledger_.top_wall_impulse += done.top.impulse;
    ledger_.body_force_work += done.body_force_work;
  }

  // The contact forces act on the few disks that touch (under 1% of list entries at the
  // paper's densities), so they are kicked apart from the tile's list of disks given a
  // force; the stream over the tile then only drifts (and applies the body force). A disk
  // without force gets the same bits either way (v + kick * 0 = v). The stream reads four
  // arrays and writes two: the displacements since the list build are not computed at
  // every step. It keeps the largest |v|^2, and the step keeps a bound on every
  // displacement (the largest displacement at the last exact check, plus dt |v|_max per
  // step since); only when the bound passes skin / 2 are the displacements computed, and
  // the list is rebuilt at the first step where one exceeds skin / 2, as with a check at
  // every step. The walls then resolve the tile's disks near them.
  void drift_tile(std::size_t t, double kick, std::uint64_t step_number, double step_time, bool timed) {
    const Clock::time_point t0 = timed ? Clock::now() : Clock::time_point{};
    TileTally& out = tiles_[t];
    out = TileTally{};
    for (const std::uint32_t i : forced_[t]) {
      p_.vx[i] += kick * p_.fx[i];
      p_.vy[i] += kick * p_.fy[i];
    }
    double gx = 0, gy = 0;
    if constexpr (has_body_force<BodyForce>) {
      gx = kick * body_force_.gx;
      gy = kick * body_force_.gy;
    }
    double moved_x = 0, moved_y = 0;
    out.fastest2 = drift_block<has_body_force<BodyForce>>(p_.x.data(), p_.y.data(), p_.vx.data(), p_.vy.data(),
                                                          sweep_.first_disk(t), sweep_.end_disk(t), s_.dt, gx, gy,
                                                          moved_x, moved_y);
    if constexpr (has_body_force<BodyForce>)
      out.body_force_work = body_force_.gx * moved_x + body_force_.gy * moved_y;
    if (!(is_wall<BottomWall> || is_wall<TopWall>)) {
      if (timed) out.drift_seconds = seconds_since(t0);
      return;
    }
    const Clock::time_point t1 = timed ? Clock::now() : Clock::time_point{};
    auto resolve = [&](const auto& wall, TiledDisks& candidates, WallTally& tally) {
      const auto mine = candidates.of_tile(t);
      // Where the drift started (to the round-off of x += dt v), for the distance moved.
      double* before = candidates.y_before.data() + candidates.tile_start[t];
      if (pruned_.enabled())
        for (std::size_t k = 0; k < mine.size(); ++k) before[k] = p_.y[mine[k]] - s_.dt * p_.vy[mine[k]];
      double wall_moved_y = 0;  // the walls' share of the tile's displacement
      if constexpr (has_body_force<BodyForce>)
        for (const std::uint32_t i : mine) wall_moved_y -= p_.y[i];
      wall.apply(p_, mine, step_number, step_time, tally);
      if constexpr (has_body_force<BodyForce>) {
        for (const std::uint32_t i : mine) wall_moved_y += p_.y[i];
        out.body_force_work += body_force_.gy * wall_moved_y;
      }
      if (pruned_.enabled())
        for (std::size_t k = 0; k < mine.size(); ++k) {
          const std::uint32_t i = mine[k];
          const double dx = s_.dt * p_.vx[i], dy = p_.y[i] - before[k];
          out.wall_move2 = std::max(out.wall_move2, dx * dx + dy * dy);
          out.wall_speed2 = std::max(out.wall_speed2, p_.vx[i] * p_.vx[i] + p_.vy[i] * p_.vy[i]);
        }
      for (std::size_t k = candidates.tile_start[t]; k < candidates.tile_start[t + 1]; ++k) {
        const std::uint32_t i = candidates.disks[k];
        const double dx = p_.x[i] - candidates.x_ref[k], dy = p_.y[i] - candidates.y_ref[k];
        out.wall_largest2 = std::max(out.wall_largest2, dx * dx + dy * dy);
      }
    };
    if constexpr (is_wall<BottomWall>) resolve(bottom_, bottom_candidates_, out.bottom);
    if constexpr (is_wall<TopWall>) resolve(top_, top_candidates_, out.top);
    if (timed) {
      out.drift_seconds = std::chrono::duration<double>(t1 - t0).count();
      out.wall_seconds = seconds_since(t1);
    }
  }

  // The hot loop, a plain function of restrict pointers so that it vectorizes. Returns
  // the largest |v|^2 of the block. The maximum is taken over the bit patterns as
  // integers, which order like the values for non-negative doubles: an integer maximum
  // vectorizes, a floating-point one does not without -ffast-math. Under a body force it
  // also sums the block's displacement (moved_x, moved_y), for the work of the force:
  // a floating-point sum, which does not vectorize, paid only by the scenes with one.
  template <bool with_body_force>
  static double drift_block(double* __restrict x, double* __restrict y, double* __restrict vx,
                            double* __restrict vy, std::size_t b, std::size_t e, double dt, double kick_gx,
                            double kick_gy, double& moved_x, double& moved_y) {
    std::int64_t fastest = 0;
    double sum_vx = 0, sum_vy = 0;
    for (std::size_t i = b; i < e; ++i) {
      if constexpr (with_body_force) {
        vx[i] += kick_gx;
        vy[i] += kick_gy;
        sum_vx += vx[i];
        sum_vy += vy[i];
      }
      x[i] += dt * vx[i];
      y[i] += dt * vy[i];
      fastest = std::max(fastest, std::bit_cast<std::int64_t>(vx[i] * vx[i] + vy[i] * vy[i]));
    }
    if constexpr (with_body_force) {
      moved_x = dt * sum_vx;
      moved_y = dt * sum_vy;
    }
    return std::bit_cast<double>(fastest);
  }

  // The largest distance of a disk from its position at the last list build.
  double largest_displacement() const {
    const double d2 = reduce_any_split(
        p_.size(), 0.0,
        [&](std::size_t b, std::size_t e, double acc) {
          const double* __restrict x = p_.x.data();
          const double* __restrict y = p_.y.data();
          const double* __restrict xr = x_ref_.data();
          const double* __restrict yr = y_ref_.data();
          std::int64_t largest = std::bit_cast<std::int64_t>(acc);  // as in drift_block
          for (std::size_t i = b; i < e; ++i) {
            const double dx = x[i] - xr[i], dy = y[i] - yr[i];
            largest = std::max(largest, std::bit_cast<std::int64_t>(dx * dx + dy * dy));
          }
          return std::bit_cast<double>(largest);
        },
        [](double a, double b) { return std::max(a, b); });
    return std::sqrt(d2);
  }

  void rebuild() {
    const double base = 1 + s_.contact_reach;
    if (s_.adapt_skin && ledger_.neighbor_builds > 0) {
      s_.skin = AdaptiveSkin::next(skin_build(), s_.largest_skin());
    }
    last_build_step_ = ledger_.steps;
    ++ledger_.neighbor_builds;
    displacement_bound_ = 0;
    const std::size_t n = p_.size();
    for_each_block(n, [&](std::size_t b, std::size_t e) {
      for (std::size_t i = b; i < e; ++i) {
        p_.x[i] = s_.box.wrap_x(p_.x[i]);
        p_.y[i] = s_.box.wrap_y(p_.y[i]);
      }
    });
    const double cutoff = s_.cutoff();
    std::vector<std::uint32_t> new_to_old;
    if (s_.reorder_every > 0 && (ledger_.neighbor_builds - 1) % s_.reorder_every == 0) {
      new_to_old = cell_order(p_, s_.box, cutoff);
      p_.permute(new_to_old);
    }
    if (carries_entries()) std::swap(old_list_, list_);
    EntryCounts counts{.inner = base, .middle = base + 0.5 * s_.skin};
    build_neighbor_list(s_.neighbor_method, p_, s_.box, cutoff, list_, s_.adapt_skin ? &counts : nullptr,
                        TileSweep::disks_per_tile);
    note_full_entries(counts.listed_once);
    entries_within_base_ = counts.within_inner;
    entries_within_mid_ = counts.within_middle;
    pair_density_ = counts.pair_density;
    if (carries_entries()) map_entries(new_to_old);
    if constexpr (needs.contacts) carry_over(contact_flags_, old_contact_flags_, std::uint8_t{0});
    if (law_.matches_hard_disks()) {
      carry_over(reach_, old_reach_, not_in_contact);
      carry_over(damping_scale_, old_damping_scale_, 1.0);
    }

    x_ref_.resize(n);
    y_ref_.resize(n);
    for_each_block(n, [&](std::size_t b, std::size_t e) {
      std::copy(p_.x.begin() + b, p_.x.begin() + e, x_ref_.begin() + b);
      std::copy(p_.y.begin() + b, p_.y.begin() + e, y_ref_.begin() + b);
      std::fill(p_.fx.begin() + b, p_.fx.begin() + e, 0.0);
      std::fill(p_.fy.begin() + b, p_.fy.begin() + e, 0.0);
    });
    select_from_list();
  }

  // What the sweep visits, from the list and the positions at the last build: the tiles'
  // reach, the row of each entry, and the disks near each wall. Tile by tile, in parallel.
  void select_from_list() {
    sweep_.plan(list_);
    const std::size_t tiles = sweep_.tiles();
    if constexpr (!needs.contacts) touching_.resize(list_.neighbors.size());
    forced_.resize(tiles);
    for (auto& f : forced_) f.clear();
    forced_now_.assign(p_.size(), 0);
    if constexpr (needs.dissipation) {
      dissipative_fx_.assign(p_.size(), 0.0);
      dissipative_fy_.assign(p_.size(), 0.0);
    }
    pruned_.invalidate(tiles);
    // The row of each entry: each row's first entry marked with its disk, then a running
    // maximum down the entries (rows ascend). Branch-free, unlike a fill per row: at the
    // paper's density most rows hold 0-3 entries, and their lengths defeat the predictor.
    row_of_.resize(list_.neighbors.size());
    for_each_block(
        tiles,
        [&](std::size_t b, std::size_t e) {
          const std::uint32_t* __restrict offsets = list_.offsets.data();
          std::size_t i0 = sweep_.first_disk(b), i1 = sweep_.end_disk(e - 1);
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
    // Between builds no disk moves more than skin / 2 plus one step, which the step()
    // guard keeps below skin / 2: disks farther than the skin from a wall cannot reach it.
    // Counted per tile for both walls in one pass, then written in place in another.
    constexpr bool bottom = is_wall<BottomWall>, top = is_wall<TopWall>;
    if constexpr (bottom || top) {
      auto near = [&](const auto& wall, std::size_t i) { return wall.plane.gap(y_ref_[i]) < s_.skin; };
      if constexpr (bottom) bottom_candidates_.tile_start.assign(tiles + 1, 0);
      if constexpr (top) top_candidates_.tile_start.assign(tiles + 1, 0);
      for_each_block(
          tiles,
          [&](std::size_t b, std::size_t e) {
            for (std::size_t t = b; t < e; ++t) {
              std::uint32_t near_bottom = 0, near_top = 0;
              for (std::size_t i = sweep_.first_disk(t); i < sweep_.end_disk(t); ++i) {
                if constexpr (bottom) near_bottom += near(bottom_, i);
                if constexpr (top) near_top += near(top_, i);
              }
              if constexpr (bottom) bottom_candidates_.tile_start[t + 1] = near_bottom;
              if constexpr (top) top_candidates_.tile_start[t + 1] = near_top;
            }
          },
          1, 16);
      auto size = [&](TiledDisks& out) {
        std::partial_sum(out.tile_start.begin(), out.tile_start.end(), out.tile_start.begin());
        out.disks.resize(out.tile_start[tiles]);
        out.x_ref.resize(out.disks.size());
        out.y_ref.resize(out.disks.size());
        out.y_before.resize(out.disks.size());
      };
      if constexpr (bottom) size(bottom_candidates_);
      if constexpr (top) size(top_candidates_);
      wall_candidates_ = wall_candidates_inner_ = 0;
      auto put = [&](TiledDisks& out, std::uint32_t& k, std::size_t i) {
        out.disks[k] = static_cast<std::uint32_t>(i);
        out.x_ref[k] = x_ref_[i];
        out.y_ref[k++] = y_ref_[i];
      };
      for_each_block(
          tiles,
          [&](std::size_t b, std::size_t e) {
            for (std::size_t t = b; t < e; ++t) {
              std::uint32_t k_bottom = bottom ? bottom_candidates_.tile_start[t] : 0;
              std::uint32_t k_top = top ? top_candidates_.tile_start[t] : 0;
              for (std::size_t i = sweep_.first_disk(t); i < sweep_.end_disk(t); ++i) {
                if constexpr (bottom)
                  if (near(bottom_, i)) put(bottom_candidates_, k_bottom, i);
                if constexpr (top)
                  if (near(top_, i)) put(top_candidates_, k_top, i);
              }
            }
          },
          1, 16);
      // What the adapted skin weighs: the candidates, and those within half the skin.
      auto count = [&](const auto& wall, const TiledDisks& c) {
        wall_candidates_ += c.disks.size();
        for (const double y : c.y_ref) wall_candidates_inner_ += wall.plane.gap(y) < 0.5 * s_.skin;
      };
      if constexpr (bottom) count(bottom_, bottom_candidates_);
      if constexpr (top) count(top_, top_candidates_);
    }
  }

  void check_settings() const {
    if (!(s_.dt > 0)) throw std::invalid_argument("time step must be positive");
    if (!(s_.skin > 0)) throw std::invalid_argument("skin " + std::to_string(s_.skin) + " must be positive");
    if (!(s_.contact_reach >= law_.reach_limit))
      throw std::invalid_argument("the list's contact reach " + std::to_string(s_.contact_reach) +
                                  " is short of the contact law's largest reach " + std::to_string(law_.reach_limit));
    const double cutoff = s_.cutoff();
    if (s_.box.lx < 3 * cutoff || (s_.box.periodic_y && s_.box.ly < 3 * cutoff))
      throw std::invalid_argument("box side shorter than 3 (1 + contact reach + skin) = " + std::to_string(3 * cutoff));
  }

  // Whether per-entry state lives across steps and so crosses list builds.
  bool carries_entries() const { return needs.contacts || law_.matches_hard_disks(); }

  // Per-entry state (contact flags, reaches) lives with the list entries; a rebuild carries
  // it over to the new list, entries new to the list get `absent`. A contact begun is a
  // pair touching now that was not touching at the previous step. Only the old entries
  // whose state is not `absent` (the touching ones, under 1% at the paper's densities) need
  // carrying: they are found in a scan of the old state, and each is looked up in the new
  // list by a binary search of its row, once per build for all the arrays. carried_ holds
  // (new entry, old entry) for them.
  void map_entries(const std::vector<std::uint32_t>& new_to_old) {
    carried_.clear();
    if (old_list_.rows() != list_.rows()) return;  // the first build: nothing touches yet
    const std::size_t n = list_.rows();
    std::vector<std::uint32_t> old_to_new;
    if (!new_to_old.empty()) {
      old_to_new.resize(n);
      for_each_block(n, [&](std::size_t b, std::size_t e) {
        for (std::size_t i = b; i < e; ++i) old_to_new[new_to_old[i]] = static_cast<std::uint32_t>(i);
      });
    }
    auto new_index = [&](std::uint32_t old) { return old_to_new.empty() ? old : old_to_new[old]; };
    auto old_index = [&](std::uint32_t i) { return new_to_old.empty() ? i : new_to_old[i]; };
    auto holds_state = [&](std::uint32_t m) {
      bool held = false;
      if constexpr (needs.contacts) held = contact_flags_[m] != 0;
      if (law_.matches_hard_disks()) held = held || reach_[m] != not_in_contact;
      return held;
    };
    // The row of pair (i, j) in a list: i's, unless the list holds a pair of one tile in its
    // lower disk's row only.
    auto row_of_pair = [](const NeighborList& list, std::uint32_t i, std::uint32_t j) {
      return list.once_within > 0 && j < i && in_one_tile(i, j, list.once_within) ? j : i;
    };
    // The old entries in blocks; row_of_ still names the old list's rows.
    const std::size_t entries = old_list_.neighbors.size(), grain = 16 * default_grain;
    std::vector<std::vector<std::pair<std::uint32_t, std::uint32_t>>> found((entries + grain - 1) / grain);
    for_each_block(entries, [&](std::size_t b, std::size_t e) {
      auto& out = found[b / grain];
      out.clear();
      auto carry = [&](std::uint32_t m) {
        const std::uint32_t oi = row_of_[m], oj = old_list_.neighbors[m];
        const std::uint32_t i = new_index(oi), j = new_index(oj);
        // The new list holds the pair in one row or in both. Each of its entries takes the
        // state of the old list's entry in its own disk's row where the old list has one,
        // else of the one in the partner's: a pair held once in the old list and twice
        // in the new gives its state to both entries, and one held twice and now once
        // takes it from one of them.
        for (const auto& [row, partner] : {std::pair{i, j}, std::pair{j, i}}) {
          if (row_of_pair(list_, row, partner) != row) continue;
          if (row_of_pair(old_list_, old_index(row), old_index(partner)) != oi) continue;
          const auto begin = list_.neighbors.begin() + list_.offsets[row];
          const auto end = list_.neighbors.begin() + list_.offsets[row + 1];
          const auto it = std::lower_bound(begin, end, partner);
          if (it != end && *it == partner) out.emplace_back(static_cast<std::uint32_t>(it - list_.neighbors.begin()), m);
        }
      };
      std::size_t m = b;
      if constexpr (needs.contacts)
        if (!law_.matches_hard_disks()) {
          // The flags alone, eight at a time: nearly all are 0.
          const std::uint8_t* flags = contact_flags_.data();
          for (; m + 8 <= e; m += 8) {
            std::uint64_t word;
            std::memcpy(&word, flags + m, 8);
            if (word != 0)
              for (std::size_t k = m; k < m + 8; ++k)
                if (flags[k]) carry(static_cast<std::uint32_t>(k));
          }
        }
      for (; m < e; ++m)
        if (holds_state(static_cast<std::uint32_t>(m))) carry(static_cast<std::uint32_t>(m));
    }, grain);
    for (const auto& f : found) carried_.insert(carried_.end(), f.begin(), f.end());
  }

  template <class T>
  void carry_over(std::vector<T>& values, std::vector<T>& old_values, T absent) {
    values.swap(old_values);
    values.resize(list_.neighbors.size());
    for_each_block(values.size(), [&](std::size_t b, std::size_t e) { std::fill(values.begin() + b, values.begin() + e, absent); });
    for (const auto& [to, from] : carried_) values[to] = old_values[from];
  }

  // Forces in two passes per block of disks with neighbors. At the paper's densities
  // under 1% of list entries touch, so the first pass is a branch-free scan of every
  // entry's distance (which also books contacts begun, as a change of the entry's touching
  // flag), and the second computes forces for the touching entries only. Entries stay in
  // row order: each disk sums its row's contacts in the order of its sorted row, and a
  // pair listed once (both disks in the tile) adds its force to the other disk as its row
  // is summed, so the order is the tile's, whatever the threads.
  //
  // Dissipated energy: the work of the non-conservative contact forces, summed per disk
  // as -dt F_i^d . v_i(t) with the synchronized velocity. With v(t) (not v(t + dt/2)) this
  // is exactly the damping's share of velocity Verlet's discrete work sum (trapezoidal
  // work summed by parts), so the energy ledger closes to the spring's O(dt^2) error.
  struct ForcePass {
    PairTally pairs;
    double closest = 1;
    double forced_next2 = 0;
  };
  ForcePass compute_forces() {
    return law_.matches_hard_disks() ? compute_forces_as<true>() : compute_forces_as<false>();
  }

  // The forces of every tile on the current list, outside a sweep (after a build).
  template <bool matched>
  ForcePass compute_forces_as() {
    const std::size_t tiles = sweep_.tiles();
    tiles_.assign(tiles, TileTally{});
    for_each_block(
        tiles,
        [&](std::size_t b, std::size_t e) {
          for (std::size_t t = b; t < e; ++t) forces_tile<matched>(t, false);
        },
        1, chunks() > 1 ? 2 : tiles + 1);
    ForcePass pass;
    for (const TileTally& t : tiles_) {
      pass.pairs += t.pairs;
      pass.closest = std::min(pass.closest, t.closest);
      pass.forced_next2 = std::max(pass.forced_next2, t.forced_next2);
    }
    return pass;
  }

  template <bool matched>
  void forces_tile(std::size_t t, bool timed) {
    const Clock::time_point t0 = timed ? Clock::now() : Clock::time_point{};
    const std::uint32_t m0 = list_.offsets[sweep_.first_disk(t)], m1 = list_.offsets[sweep_.end_disk(t)];
    std::uint8_t* touching;
    if constexpr (needs.contacts)
      touching = contact_flags_.data();
    else
      touching = touching_.data();
    TileTally& out = tiles_[t];
    if (pruned_.enabled()) {
      double wall_move2 = 0;
      for (const std::uint32_t u : sweep_.reached(t)) wall_move2 = std::max(wall_move2, tiles_[u].wall_move2);
      if (pruned_.stale(t, std::sqrt(wall_move2))) {
        if (pruned_.shell_now() > 0) prune<matched>(t, m0, m1, touching, pruned_.shell_now());
        pruned_.pruned(t);
      }
    }
    if (pruned_.enabled() && !pruned_.scans_all(t)) {
      const auto& kept = pruned_.entries(t);
      out.pairs.contacts_begun +=
          scan_distances<matched, true>(0, static_cast<std::uint32_t>(kept.size()), kept.data(), touching);
    } else {
      out.pairs.contacts_begun += scan_distances<matched, false>(m0, m1, nullptr, touching);
    }
    // Only the disks that had a force need it cleared (all forces are zeroed at builds).
    std::vector<std::uint32_t>& forced = forced_[t];
    for (const std::uint32_t i : forced) {
      p_.fx[i] = p_.fy[i] = 0;
      forced_now_[i] = 0;
    }
    forced.clear();
    out.closest = add_contact_forces<matched>(m0, m1, sweep_.first_disk(t), sweep_.end_disk(t), touching, forced,
                                              out.pairs);
    if (pruned_.enabled()) {  // the next drift's speeds bound the pruned entries' moves
      const double dt = s_.dt;
      for (const std::uint32_t i : forced) {
        const double vx = p_.vx[i] + dt * p_.fx[i], vy = p_.vy[i] + dt * p_.fy[i];
        out.forced_next2 = std::max(out.forced_next2, vx * vx + vy * vy);
      }
    }
    if (timed) out.force_seconds = seconds_since(t0);
  }

  // Tile t's entries in [m0, m1) closer than 1 + the law's largest reach + shell become
  // the ones it scans (pruned_entries.hpp). The others are marked not touching, as their
  // scan would mark them, and a contact of theirs has ended; a contact is touching, so
  // only the few touching ones need it.
  template <bool matched>
  void prune(std::size_t t, std::uint32_t m0, std::uint32_t m1, std::uint8_t* __restrict touching, double shell) {
    const double* __restrict x = p_.x.data();
    const double* __restrict y = p_.y.data();
    const std::uint32_t* __restrict row = row_of_.data();
    const std::uint32_t* __restrict col = list_.neighbors.data();
    const Box box = s_.box;
    const double within = 1 + law_.reach_limit + shell, within2 = within * within;
    auto& kept = pruned_.entries(t);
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
        if constexpr (matched) end_contact(m);
      }
    }
    kept.resize(count);
  }

  // touching[m] = (entry m overlaps); returns the contacts begun (i < j, was not touching).
  // With hard-disk matching, touching[m] = (entry m may be in contact): within its reach if
  // it is in contact (else the contact has ended), or within a bound on the reach its
  // approach would give if it is not; its contacts are begun in add_contact_forces. The
  // bound: a contact begins at r < 1 + c u_n, and u_n = closing / r <= closing for r >= 1,
  // with closing = -(v_i - v_j) . (x_i - x_j), which needs no square root. Most entries
  // within the largest reach approach slowly, so this leaves few to look at closely.
  // The entries scanned: [k0, k1) itself, or `listed`: those that listed[k0, k1) names.
  template <bool matched, bool listed>
  std::uint64_t scan_distances(std::uint32_t k0, std::uint32_t k1, const std::uint32_t* __restrict entries,
                               std::uint8_t* __restrict touching) {
    const double* __restrict x = p_.x.data();
    const double* __restrict y = p_.y.data();
    const double* __restrict vx = p_.vx.data();
    const double* __restrict vy = p_.vy.data();
    const std::uint32_t* __restrict row = row_of_.data();
    const std::uint32_t* __restrict col = list_.neighbors.data();
    double* __restrict reach = reach_.data();
    double* __restrict damping = damping_scale_.data();
    const Box box = s_.box;
    const double per_speed = law_.reach_per_speed, limit = law_.reach_limit;
    std::uint64_t begun = 0;
    for (std::uint32_t k = k0; k < k1; ++k) {
      const std::uint32_t m = listed ? entries[k] : k;
      const std::uint32_t i = row[m], j = col[m];
      const auto [dx, dy] = box.separation(x[i] - x[j], y[i] - y[j]);
      const double d2 = dx * dx + dy * dy;
      if constexpr (matched) {
        // Under 1% of entries are in contact: the branches on it are predictable, one on
        // `now` would not be.
        const double closing = -((vx[i] - vx[j]) * dx + (vy[i] - vy[j]) * dy);
        const double held = reach[m];
        const bool in_contact = held != not_in_contact;
        const double r = in_contact ? held : std::min(limit, per_speed * std::max(0.0, closing));
        const std::uint8_t now = d2 < (1 + r) * (1 + r);
        touching[m] = now;
        if (in_contact && !now) [[unlikely]] {
          reach[m] = not_in_contact;  // end_contact, through the restrict pointers
          damping[m] = 1;
        }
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
  // if none touch), for the watchdog. With hard-disk matching an entry's contact begins
  // once it is within the reach of its approach speed, which it then keeps until it is out
  // of it again; where a pair is in both rows, both entries see the same bits (the
  // separation and the velocity difference change sign exactly), so they agree on it.
  template <bool matched>
  double add_contact_forces(std::uint32_t m0, std::uint32_t m1, std::size_t tile_begin, std::size_t tile_end,
                            const std::uint8_t* touching, std::vector<std::uint32_t>& forced, PairTally& acc) {
    double closest = 1;
    const double dt = s_.dt;
    const Law law = law_;
    const Box box = s_.box;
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
      const std::uint32_t row_end = list_.offsets[i + 1];
      double fx = 0, fy = 0, fdx = 0, fdy = 0;
      for (; m < row_end; ++m) {
        if (!touching[m]) continue;
        const std::uint32_t j = list_.neighbors[m];
        const auto [dx, dy] = box.separation(p_.x[i] - p_.x[j], p_.y[i] - p_.y[j]);
        const double r = std::sqrt(dx * dx + dy * dy);
        closest = std::min(closest, r);
        const double nx = dx / r, ny = dy / r;
        const double approach = -((p_.vx[i] - p_.vx[j]) * nx + (p_.vy[i] - p_.vy[j]) * ny);
        double contact = 1;  // the distance at which the spring is relaxed
        if constexpr (matched) {
          double& reach = reach_[m];
          if (reach == not_in_contact) {
            // A contact begins as it crosses in: at most one step's approach inside its
            // reach. A pair already deeper in (its approach sped up by a third disk while
            // it sat within the new reach) begins one step's approach inside where it is,
            // else the spring would start loaded and put energy in. A pair overlapping
            // (r < 1) is in contact whatever its motion, at reach 0, as with the plain law.
            const double start = std::max(0.0, std::min(law.reach(approach), r - 1 + approach * dt));
            if (!(r < 1 + start)) continue;
            reach = start;
            damping_scale_[m] = start > 0 ? hard_damping_scale(r, approach, p_.vx[i] - p_.vx[j], p_.vy[i] - p_.vy[j]) : 1;
            if constexpr (needs.contacts) acc.contacts_begun += i < j;
          } else if (!(r < 1 + reach)) {
            end_contact(m);
            continue;
          }
          contact = 1 + reach;
        }
        const ContactForce c = law.evaluate(contact - r, approach, matched ? damping_scale_[m] : 1.0);
        const double px = c.normal_force * nx, py = c.normal_force * ny;
        fx += px;
        fy += py;
        // The pair's only entry (both disks in this tile): j's force too.
        const bool once = j >= tile_begin && j < tile_end;
        if (once) {
          mark(j);
          p_.fx[j] -= px;
          p_.fy[j] -= py;
        }
        if constexpr (needs.dissipation) {
          const double qx = c.dissipative_force * nx, qy = c.dissipative_force * ny;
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
      p_.fx[i] += fx;
      p_.fy[i] += fy;
      if constexpr (needs.dissipation) {
        dissipative_fx_[i] += fdx;
        dissipative_fy_[i] += fdy;
      }
    }
    // Each disk's dissipation once its force is whole: j's comes from rows before and after.
    if constexpr (needs.dissipation) {
      const double h = first_step_ ? 0.0 : 0.5 * dt;
      for (const std::uint32_t k : forced) {
        double vx = p_.vx[k] + h * p_.fx[k], vy = p_.vy[k] + h * p_.fy[k];
        if constexpr (has_body_force<BodyForce>) {
          vx += h * body_force_.gx;
          vy += h * body_force_.gy;
        }
        acc.dissipated_energy -= dt * (dissipative_fx_[k] * vx + dissipative_fy_[k] * vy);
        dissipative_fx_[k] = dissipative_fy_[k] = 0;
      }
    }
    return closest;
  }

  // A matched contact begins farther out than the hard disks touch, where an oblique pair
  // approaches faster along its line of centres (the line turns as they close in), so the
  // dashpot, calibrated head-on, would take more energy than the hard collision takes,
  // (1 - alpha^2) of the normal kinetic energy at touching. Scaling the damping of this
  // contact by (u_n at touching / u_n now)^2 gives the hard loss to first order in the
  // damping. The straight flight keeps the relative speed w and the angular momentum r u_t,
  // so at touching u_n^2 = w^2 - (r u_t)^2; a pair that would miss as hard disks
  // (u_n^2 < 0 there) grazes undamped.
  static double hard_damping_scale(double r, double approach, double dvx, double dvy) {
    const double w2 = dvx * dvx + dvy * dvy;
    const double tangential2 = std::max(0.0, w2 - approach * approach);
    const double at_touching2 = w2 - r * r * tangential2;
    return std::clamp(at_touching2 / (approach * approach), 0.0, 1.0);
  }

  [[noreturn]] void throw_too_fast(double fastest) const {
    std::size_t k = 0;
    for (std::size_t i = 0; i < p_.size(); ++i)
      if (std::hypot(p_.vx[i], p_.vy[i]) > std::hypot(p_.vx[k], p_.vy[k])) k = i;
    std::ostringstream m;
    m << watchdog_where(ledger_.steps + 1, time()) << "disk " << p_.id[k] << " moves " << s_.dt * fastest
      << " diameters in one step (speed " << fastest << "), more than (1 - overlap limit) / 2 = "
      << 0.5 * (1 - s_.overlap_limit) << ": disks could pass through each other unseen; the time step is too long";
    throw WatchdogError(m.str());
  }

  // Names the most overlapping pair: reached only when the run stops.
  [[noreturn]] void throw_overlap() const {
    double worst = 1;
    std::uint32_t wi = 0, wj = 0;
    for (std::uint32_t i = 0; i < p_.size(); ++i)
      for (std::uint32_t m = list_.offsets[i]; m < list_.offsets[i + 1]; ++m) {
        const std::uint32_t j = list_.neighbors[m];
        const double r = std::sqrt(squared_distance(p_, s_.box, i, j));
        if (r < worst) worst = r, wi = i, wj = j;
      }
    std::ostringstream m;
    m << watchdog_where(ledger_.steps, time()) << "disks " << p_.id[wi] << " and " << p_.id[wj] << " overlap by "
      << 1 - worst << " diameters, past the limit " << s_.overlap_limit << " (relative speed "
      << std::hypot(p_.vx[wi] - p_.vx[wj], p_.vy[wi] - p_.vy[wj]) << "): the contact is too soft for these speeds";
    throw WatchdogError(m.str());
  }

  DemSettings s_;
  Law law_;
  Particles p_;
  BottomWall bottom_;
  TopWall top_;
  BodyForce body_force_;
  PrunedEntries pruned_;
  Ledger ledger_;
  PhaseTimes times_;
  bool first_step_ = true;
  double displacement_bound_ = 0;  // >= every disk's distance from its position at the list build
  std::uint64_t last_build_step_ = 0;
  // The list's entries within 1 + contact reach, and within that plus skin / 2, of their
  // disk when it was built: what an adapted skin weighs (counted only with adapt_skin).
  std::uint64_t entries_within_base_ = 0, entries_within_mid_ = 0;
  double pair_density_ = 0;  // of the disks at the build (neighbor/pair_density.hpp), with adapt_skin

  NeighborList list_;
  std::vector<double> x_ref_, y_ref_;
  TileSweep sweep_;
  std::size_t chunks_now_ = 1;         // of the last sweep
  std::vector<TileTally> tiles_;       // of the last sweep or force pass
  std::vector<std::uint32_t> row_of_;  // the disk whose row holds each list entry
  std::vector<std::vector<std::uint32_t>> forced_;  // per tile: disks given a force
  // Which entries touch now: the contact flags themselves when collisions are counted.
  [[no_unique_address]] std::conditional_t<needs.contacts, Empty, std::vector<std::uint8_t>> touching_;
  [[no_unique_address]] std::conditional_t<is_wall<BottomWall>, TiledDisks, Empty> bottom_candidates_;
  [[no_unique_address]] std::conditional_t<is_wall<TopWall>, TiledDisks, Empty> top_candidates_;
  // Per disk: whether it is in its tile's forced_ list this step (a pair listed once gives
  // a force to a disk from another's row), and its contact forces' dissipative part, summed
  // until its force is whole (needs.dissipation).
  std::vector<std::uint8_t> forced_now_;
  std::vector<double> dissipative_fx_, dissipative_fy_;
  // The entries of the full list (each pair in both rows), which the builder's counts are
  // of (once_within_tiles.hpp); with adapt_skin only.
  std::uint64_t full_entries_ = 0;
  std::uint64_t wall_candidates_ = 0, wall_candidates_inner_ = 0;  // at the build, within skin and skin / 2
  void note_full_entries(std::size_t once) { full_entries_ = list_.neighbors.size() + once; }
  NeighborList old_list_;  // the previous list, while per-entry state is carried over (carries_entries)
  std::vector<std::pair<std::uint32_t, std::uint32_t>> carried_;  // (entry of list_, its entry in old_list_) with state (map_entries)
  // Hard-disk matching: each entry's reach while in contact, not_in_contact otherwise
  // (empty without matching).
  static constexpr double not_in_contact = -1;
  std::vector<double> reach_, old_reach_;
  std::vector<double> damping_scale_, old_damping_scale_;  // per entry, while in contact (hard_damping_scale), else 1
  // (a state saved by an older build may hold its last contact's until the next build; it is never read)
  void end_contact(std::uint32_t m) {
    reach_[m] = not_in_contact;
    damping_scale_[m] = 1;
  }
  [[no_unique_address]] std::conditional_t<needs.contacts, std::vector<std::uint8_t>, Empty> contact_flags_;
  [[no_unique_address]] std::conditional_t<needs.contacts, std::vector<std::uint8_t>, Empty> old_contact_flags_;
};

}  // namespace shaker
