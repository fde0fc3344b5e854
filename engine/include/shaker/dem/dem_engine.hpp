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
//
// The parts: drift.hpp (the streams over all disks), wall_candidates.hpp (the disks near
// each wall and the walls' part of the drift), pair_pass.hpp (a tile's contact forces),
// entry_state.hpp (the state of the list's entries, carried across builds), tile_sweep.hpp
// (the order of the step's work over threads), step_watchdog.hpp (the step's own checks),
// tile_ranks.hpp (one system divided over processes: each steps a run of the tiles).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include "shaker/contact/contact_law.hpp"
#include "shaker/dem/dem_settings.hpp"
#include "shaker/dem/dem_state.hpp"
#include "shaker/dem/drift.hpp"
#include "shaker/dem/entry_state.hpp"
#include "shaker/dem/pair_pass.hpp"
#include "shaker/dem/step_watchdog.hpp"
#include "shaker/dem/tile_ranks.hpp"
#include "shaker/dem/tile_sweep.hpp"
#include "shaker/dem/tile_tally.hpp"
#include "shaker/dem/wall_candidates.hpp"
#include "shaker/effects/body_force.hpp"
#include "shaker/neighbor/adaptive_skin.hpp"
#include "shaker/neighbor/neighbor_list.hpp"
#include "shaker/neighbor/once_within_tiles.hpp"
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

template <AnyContactLaw Law, DemWall BottomWall, DemWall TopWall, BodyForceField BodyForce, PairNeeds needs>
class DemEngine {
  using Pairs = PairPass<Law, needs, BodyForce>;
  using Entries = typename Pairs::Entries;

 public:
  DemEngine(const DemSettings& settings, Law law, Particles initial, BottomWall bottom = {}, TopWall top = {},
            BodyForce body_force = {})
      : s_(settings), law_(law), p_(std::move(initial)), bottom_(bottom), top_(top), body_force_(body_force),
        pruned_(settings.prune_shell) {
    check_settings();
    divide_over_ranks();
    rebuild();
    ledger_.pairs += compute_forces().pairs;
  }

  // Continues from a saved state (same settings, law and walls as the run that saved it).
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
    divide_over_ranks();
    if (list_.rows() != p_.size() || x_ref_.size() != p_.size() || y_ref_.size() != p_.size())
      throw std::invalid_argument("saved engine state is inconsistent");
    entries_.load(saved, list_.neighbors.size(), law_);
    // A state holds its list as the engine holds it (a checkpoint of an older format is
    // brought to that form when read: io/checkpoint_formats.hpp); this marks it so.
    const std::size_t saved_entries = list_.neighbors.size();
    const std::size_t once = list_once_within_tiles(list_, TileSweep::disks_per_tile);
    listed_entries_ = list_.neighbors.size();
    full_entries_ = listed_entries_ + once;
    if (list_.neighbors.size() != saved_entries)
      throw std::invalid_argument("saved neighbor list holds pairs of one tile in both rows, not in the engine's form");
    select_from_list();
    // A function of the positions at the build, which the state holds: counted again.
    if (s_.adapt_skin) pair_density_ = pair_density(x_ref_, y_ref_, s_.box, list_.cutoff);
    for (std::uint32_t i = 0; i < p_.size(); ++i)
      if (p_.fx[i] != 0 || p_.fy[i] != 0) pairs_.note_forced(sweep_.tile_of(i), i);
  }

  // The saved state of the whole system. Divided over ranks, a rank holds only its own
  // disks' rows and their state: there gathered_state() gives it.
  DemState state() const {
    if (ranks_) throw std::logic_error("the state of a run divided over ranks is gathered: gathered_state()");
    return state_of_own_rows();
  }

 private:
  // The state, with the list and its entries' state as this process holds them: every
  // row alone, its own rows divided over ranks.
  DemState state_of_own_rows() const {
    DemState s{.particles = p_,
               .x_ref = x_ref_,
               .y_ref = y_ref_,
               .list = list_,
               .contact_flags = {},
               .contact_history = {},
               .ledger = ledger_,
               .first_step = first_step_,
               .displacement_bound = displacement_bound_,
               .skin = s_.skin,
               .last_build_step = last_build_step_,
               .entries_within_base = entries_within_base_,
               .entries_within_mid = entries_within_mid_};
    entries_.save(s);
    return s;
  }

 public:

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
    pruned_.begin_step(s_.dt, 1 + law_.largest_reach(), s_.cutoff());
    const Clock::time_point sweep_start = Clock::now();
    const bool timed = step_number % timed_every == 0;
    sweep(kick, step_number, step_time, timed);
    TileTally done = sweep_totals();
    account_sweep(sweep_start, timed);

    const double fastest = std::sqrt(done.fastest2);
    if (!std::isfinite(fastest)) throw_non_finite(p_, p_.vx, p_.vy, watchdog_where(step_number, time()));
    // Two disks each moving (1 - overlap_limit) / 2 per step close by 1 - overlap_limit:
    // beyond that a pair can go from apart to past the limit, or through each other,
    // between two looks of the overlap check.
    if (s_.dt * fastest > 0.5 * (1 - s_.overlap_limit))
      throw_too_fast(p_, s_.dt, fastest, s_.overlap_limit, ledger_.steps + 1, time());
    // Inflated by far more than the round-off of x += dt v, so that it stays a bound.
    displacement_bound_ += s_.dt * fastest * (1 + 1e-9);
    ledger_.steps = step_number;
    ledger_.time = step_time;
    add_wall_tallies(done);
    displacement_bound_ = std::max(displacement_bound_, std::sqrt(done.wall_largest2));
    if (displacement_bound_ > half_skin) {
      {
        ScopedTimer t(times_.integrate, chunks_now_);
        if (ranks_) {  // each rank its own disks'
          displacement_bound_ = largest_displacement(p_.x, p_.y, x_ref_, y_ref_, ranks_->own_first_disk(p_.size()),
                                                     ranks_->own_end_disk(p_.size()));
          ranks_->transport().max(std::span(&displacement_bound_, 1));
        } else {
          displacement_bound_ = largest_displacement(p_.x, p_.y, x_ref_, y_ref_);
        }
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
    if (1 - done.closest > s_.overlap_limit) throw_overlap(p_, s_.box, list_, s_.overlap_limit, ledger_.steps, time());
  }

  // Divided over ranks, each rank holds its own disks and its ghosts as they are now, and
  // the others as they were at the last build: this gives every rank every disk's
  // position, velocity and force, so that particles() and synchronized_velocities() are
  // the whole system's until the next step. Collective; alone it does nothing.
  void gather_particles() {
    if (!ranks_) return;
    for (auto* a : {&p_.x, &p_.y, &p_.vx, &p_.vy, &p_.fx, &p_.fy}) ranks_->all_gather(*a);
  }
  // Divided over ranks: the whole system's state, on rank 0, as one process would save it
  // (a state saved under any number of ranks continues under any other, or alone); the
  // other ranks get theirs, not to be saved. Collective. Alone: state().
  DemState gathered_state() {
    if (!ranks_) return state();
    gather_particles();
    for (auto* a : {&x_ref_, &y_ref_}) ranks_->all_gather(*a);
    DemState whole = state_of_own_rows();
    ranks_->gather_rows(whole);
    return whole;
  }

  // Divided over ranks: what this rank exchanges at each step (the benchmarks' figures).
  struct GhostTraffic {
    std::size_t peers = 0, tiles_received = 0, bytes_sent = 0;
  };
  GhostTraffic ghost_traffic() const {
    if (!ranks_) return {};
    return {.peers = ranks_->peers(),
            .tiles_received = ranks_->ghost_tiles(),
            .bytes_sent = ranks_->ghost_bytes_sent(p_.size())};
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

  // Elastic energy stored in the current contacts.
  double potential_energy() const { return stored_energy(p_, s_.box, list_, law_, entries_.history()); }

  // Bytes held by the engine's arrays (capacities), for the benchmarks' memory per disk.
  std::size_t memory_bytes() const {
    auto bytes = [](const auto& v) { return v.capacity() * sizeof(v[0]); };
    return bytes(p_.x) + bytes(p_.y) + bytes(p_.vx) + bytes(p_.vy) + bytes(p_.fx) + bytes(p_.fy) + bytes(p_.id) +
           bytes(list_.offsets) + bytes(list_.neighbors) + bytes(x_ref_) + bytes(y_ref_) + pruned_.bytes() +
           pairs_.bytes() + entries_.bytes() + walls_.bytes();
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
            .scanned_share = full_entries_ > 0 ? static_cast<double>(listed_entries_) / full_entries_ : 1,
            .walls_inner = static_cast<double>(walls_near_inner_) / n,
            .walls_outer = static_cast<double>(walls_near_ - walls_near_inner_) / n};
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
  // The phase split is clocked on one step in this many (the clock costs ~1% if read
  // around every tile of every step), and scaled up.
  static constexpr std::uint64_t timed_every = 16;
  using Clock = std::chrono::steady_clock;

  std::size_t chunks() const { return sweep_.chunks_for(available_threads()); }

  typename Pairs::Context pair_context() {
    return {p_, list_, entries_, pruned_, sweep_, tiles_, law_, body_force_, s_.box, s_.dt, first_step_};
  }

  // One pass over the tiles: kick, drift and walls, then the forces on the current list.
  void sweep(double kick, std::uint64_t step_number, double step_time, bool timed) {
    // Each tile's tally is cleared by the thread that drifts it: cleared here, on the
    // calling thread, every tally would move between the cores' caches at every step.
    if (tiles_.size() != sweep_.tiles()) tiles_.resize(sweep_.tiles());
    chunks_now_ = chunks();
    const typename Pairs::Context context = pair_context();
    const auto forces = [&](std::size_t t) { pairs_.tile(t, context, timed); };
    sweep_.run(
        chunks_now_, [&](std::size_t t) { drift_tile(t, kick, step_number, step_time, timed); }, forces, timed);
    if (ranks_) {
      // The tiles whose rows reach another rank's take their forces once its ghosts are here.
      ranks_->share_ghosts(p_, tiles_);
      sweep_.run_deferred(chunks_now_ > 1, forces);
    }
  }

  TileTally sweep_totals() { return ranks_ ? ranks_->joined(tiles_) : joined(tiles_); }

  // Books the sampled phase split (thread-seconds: the chunks' busy time, and the time
  // they waited for each other).
  void account_sweep(Clock::time_point start, bool timed) {
    if (timed) book_sweep(times_, tiles_, chunks_now_, seconds_since(start), timed_every);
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
  //
  // The calling thread read the tile's tally at the last step's join, so with several
  // threads its cache lines are shared with that core: they are fetched for writing as
  // the drift starts, and the tally is built on the stack and written when the drift is
  // done, so that the drift's stores do not wait behind the fetch (with the cores far
  // apart ~0.09 us a tile of another thread than the caller's: bench/README.md, Threads).
  void drift_tile(std::size_t t, double kick, std::uint64_t step_number, double step_time, bool timed) {
    const Clock::time_point t0 = timed ? Clock::now() : Clock::time_point{};
    fetch_for_writing(tiles_[t]);
    TileTally out;
    for (const std::uint32_t i : pairs_.forced(t)) {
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
    if constexpr (!Walls::any) {
      if (timed) out.drift_seconds = seconds_since(t0);
    } else {
      const Clock::time_point t1 = timed ? Clock::now() : Clock::time_point{};
      walls_.resolve(t, p_, bottom_, top_, step_number, step_time, s_.dt, pruned_.enabled(), body_force_, out);
      if (timed) {
        out.drift_seconds = std::chrono::duration<double>(t1 - t0).count();
        out.wall_seconds = seconds_since(t1);
      }
    }
    tiles_[t] = out;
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
    const bool reorder = s_.reorder_every > 0 && (ledger_.neighbor_builds - 1) % s_.reorder_every == 0;
    // Divided over ranks, a reorder sorts every disk: each rank's to every rank. Else a
    // rank wraps its own, and its ghosts come wrapped from their owners.
    if (ranks_ && reorder)
      for (auto* a : {&p_.x, &p_.y, &p_.vx, &p_.vy}) ranks_->all_gather(*a);
    const std::size_t wrap_first = ranks_ && !reorder ? ranks_->own_first_disk(n) : 0;
    const std::size_t wrap_end = ranks_ && !reorder ? ranks_->own_end_disk(n) : n;
    for_each_block(wrap_end - wrap_first, [&](std::size_t b, std::size_t e) {
      for (std::size_t i = wrap_first + b; i < wrap_first + e; ++i) {
        p_.x[i] = s_.box.wrap_x(p_.x[i]);
        p_.y[i] = s_.box.wrap_y(p_.y[i]);
      }
    });
    const double cutoff = s_.cutoff();
    std::vector<std::uint32_t> new_to_old;
    if (reorder) {
      new_to_old = cell_order(p_, s_.box, cutoff);
      p_.permute(new_to_old);
    }
    entries_.set_aside(list_);
    // A reorder moves disks between ranks, and their entries' state with them.
    std::vector<std::uint32_t> old_row_of;
    if (ranks_ && reorder) {
      old_row_of = pairs_.row_of();
      entries_.share_held(ranks_->transport(), law_, old_row_of);
    }
    EntryCounts counts{.inner = base, .middle = base + 0.5 * s_.skin};
    // Divided over ranks: the ghosts of this build, with their present positions, and the
    // disks a rank's rows are listed from (its own and its ghosts).
    ListPart part;
    std::vector<std::uint32_t> seen;
    if (ranks_) {
      ranks_->share_extents(p_.x, s_.box);
      ranks_->plan(s_.box, cutoff);
      if (!reorder) ranks_->share_ghosts(p_);
      for (const std::uint32_t t : ranks_->present_tiles())
        for (std::size_t i = TileRanks::first_disk(t); i < TileRanks::end_disk(t, n); ++i)
          seen.push_back(static_cast<std::uint32_t>(i));
      part = {.begin = ranks_->own_first_disk(n), .end = ranks_->own_end_disk(n), .seen = seen};
    }
    build_neighbor_list(s_.neighbor_method, p_, s_.box, cutoff, list_, s_.adapt_skin ? &counts : nullptr,
                        TileSweep::disks_per_tile, part);
    listed_entries_ = list_.neighbors.size();
    std::uint64_t count[] = {listed_entries_, counts.listed_once, counts.within_inner, counts.within_middle};
    if (ranks_) ranks_->transport().sum(count);
    listed_entries_ = count[0];
    full_entries_ = count[0] + count[1];
    entries_within_base_ = count[2];
    entries_within_mid_ = count[3];
    pair_density_ = counts.pair_density;
    if (ranks_ && s_.adapt_skin) pair_density_ = ranks_->pair_density(p_, s_.box, cutoff);
    // row_of still names the old list's rows.
    entries_.carry_to(list_, ranks_ && reorder ? old_row_of : pairs_.row_of(), new_to_old, law_);

    x_ref_.resize(n);
    y_ref_.resize(n);
    auto at_build = [&](std::size_t b, std::size_t e) {
      std::copy(p_.x.begin() + b, p_.x.begin() + e, x_ref_.begin() + b);
      std::copy(p_.y.begin() + b, p_.y.begin() + e, y_ref_.begin() + b);
      std::fill(p_.fx.begin() + b, p_.fx.begin() + e, 0.0);
      std::fill(p_.fy.begin() + b, p_.fy.begin() + e, 0.0);
    };
    if (ranks_)  // the disks this rank holds as they are: its own and its ghosts
      for (const std::uint32_t t : ranks_->present_tiles()) at_build(TileRanks::first_disk(t), TileRanks::end_disk(t, n));
    else
      for_each_block(n, at_build);
    select_from_list(false);
  }

  // What the sweep visits, from the list and the positions at the last build: the tiles'
  // reach, the row of each entry, and the disks near each wall.
  // `plan_ranks`: the ghosts too, from a list the ranks did not just build (a saved one,
  // whose positions at the build every rank holds).
  void select_from_list(bool plan_ranks = true) {
    if (ranks_) {
      const std::size_t tiles = TileRanks::tiles_of(p_.size());
      sweep_.plan(list_, ranks_->own_first(tiles), ranks_->own_end(tiles));
      if (plan_ranks) {
        ranks_->measure_extents(x_ref_, s_.box);
        ranks_->plan(s_.box, list_.cutoff);
      }
    } else {
      sweep_.plan(list_);
    }
    pairs_.plan(list_, sweep_, p_.size());
    pruned_.invalidate(sweep_.tiles());
    walls_.select(sweep_, x_ref_, y_ref_, bottom_, top_, s_.skin);
    std::uint64_t near[] = {walls_.count(), walls_.count_inner()};
    if (ranks_) ranks_->transport().sum(near);  // each rank selected its own tiles'
    walls_near_ = near[0];
    walls_near_inner_ = near[1];
  }

  void check_settings() const {
    if (!(s_.dt > 0)) throw std::invalid_argument("time step must be positive");
    if (!(s_.skin > 0)) throw std::invalid_argument("skin " + std::to_string(s_.skin) + " must be positive");
    if (!(s_.contact_reach >= law_.largest_reach()))
      throw std::invalid_argument("the list's contact reach " + std::to_string(s_.contact_reach) +
                                  " is short of the contact law's largest reach " +
                                  std::to_string(law_.largest_reach()));
    const double cutoff = s_.cutoff();
    if (s_.box.lx < 3 * cutoff || (s_.box.periodic_y && s_.box.ly < 3 * cutoff))
      throw std::invalid_argument("box side shorter than 3 (1 + contact reach + skin) = " + std::to_string(3 * cutoff));
  }

  // The forces of every tile on the current list, outside a sweep (after a build).
  ForcePass compute_forces() {
    tiles_.assign(sweep_.tiles(), TileTally{});
    const ForcePass pass = pairs_.all_tiles(pair_context(), chunks() > 1);
    if (!ranks_) return pass;
    const TileTally total = ranks_->joined(tiles_);
    return {.pairs = total.pairs, .closest = total.closest, .forced_next2 = total.forced_next2};
  }

  // With settings.ranks of more than one rank, this process steps its share of the tiles.
  void divide_over_ranks() {
    if (!s_.ranks || s_.ranks->size() < 2) return;
    if (s_.neighbor_method != NeighborMethod::cell_list)
      throw std::invalid_argument("a run divided over ranks lists its rows with the cell list, not the k-d tree");
    ranks_.emplace(*s_.ranks);
  }

  using Walls = WallCandidates<BottomWall, TopWall>;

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
  // The list's entries, and those of the full list (each pair in both rows), which the
  // builder's counts are of (once_within_tiles.hpp): over every rank's rows.
  std::uint64_t listed_entries_ = 0, full_entries_ = 0;
  std::uint64_t walls_near_ = 0, walls_near_inner_ = 0;  // the wall candidates, and those within skin / 2
  std::optional<TileRanks> ranks_;  // divided over ranks: this rank's share

  NeighborList list_;
  std::vector<double> x_ref_, y_ref_;
  TileSweep sweep_;
  std::size_t chunks_now_ = 1;    // of the last sweep
  std::vector<TileTally> tiles_;  // of the last sweep or force pass
  Entries entries_;
  Pairs pairs_;
  Walls walls_;
};

}  // namespace shaker
