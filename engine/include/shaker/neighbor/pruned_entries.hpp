#pragma once
// The entries of the neighbor list that a step scans, tile by tile.
//
// A Verlet list holds every pair that can touch before the next build, so most of its
// entries are far from touching at any one step, and the scan of their distances is most
// of the force pass. A tile may keep only the entries that were closer than
// 1 + contact reach + shell (shell < skin) when it was last pruned, and scan those, until
// its disks or their neighbors may have moved shell / 2 since: an entry left out was
// then farther than 1 + reach + shell, so it is still farther than 1 + reach, where no
// contact law touches. Its scan would have marked it not touching, and pruning marks it
// so: the trajectory is bitwise that of a scan of every entry, whatever the shell.
// (GROMACS prunes its pair lists between builds on the same kind of bound.)
//
// The bound on how far a disk moved since its tile was pruned: `moved` sums, step by
// step, a bound on the distance any disk moved in the step. A disk the walls left alone
// moved dt |v|, and its speed is bounded before the step: every disk's speed after its
// last drift and the walls, and for the disks with a contact force the speed their next
// kick gives. A disk near a wall has its move measured (drift and wall together). A tile
// pruned at a step records the sum before that step (counting that step once more than
// it needs to); at a later step it adds the step's speed bound, or the moves measured at
// the walls of the tiles its rows reach if larger (their drift is done when its forces
// are).
//
// The shell: a wide one keeps more entries, a narrow one prunes more often. Per step and
// entry, pruning costs prune_cost / (steps a pruned list lasts) in units of one entry's
// scan, and the scan the share of entries kept, taken as for a gas of uniform density;
// the shell is the one that minimizes the sum, at the typical step move, and tiles scan
// every entry where no shell brings the sum under worth_below. The constants are
// measured (bench/README.md). The adapted skin (adaptive_skin.hpp) weighs this model.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "shaker/util/scratch_vector.hpp"

namespace shaker {

class PrunedEntries {
 public:
  // `shell` < 0: chosen by the cost model; 0: every entry scanned; > 0: this shell.
  explicit PrunedEntries(double shell) : fixed_shell_(shell) {}

  // One prune costs ~prune_cost scans of the entries it reads; a shell is taken where its
  // cost is under worth_below of the full scan's (the scan through a list of indices costs
  // more than over a range, which the full scan is).
  static constexpr double prune_cost = 2.2;
  static constexpr double worth_below = 0.7;
  // The shells the model weighs: this many, evenly spaced up to the list's own shell.
  static constexpr int shells_weighed = 32;

  // The model per step, in scans of one entry: the prunes of `all` entries, one each time
  // a disk may have moved shell / 2 at `move` a step (a prune every step at the least),
  // and the scan of the `kept` ones. `all` and `kept` in one unit: entries, or shares.
  static double cost(double all, double kept, double shell, double move) {
    const double lasts = std::max(shell / (2 * move) - 1, 1.0);  // steps, less the one counted twice
    return prune_cost * all / lasts + kept;
  }

  bool enabled() const { return fixed_shell_ != 0; }
  // Prunes so far, all tiles (read between steps).
  std::uint64_t prunes() const {
    std::uint64_t total = 0;
    for (const std::uint64_t p : prunes_) total += p;
    return total;
  }

  // After a list build (and at the start): every tile scans all its entries until it
  // prunes.
  void invalidate(std::size_t tiles) {
    entries_.resize(tiles);
    prunes_.resize(tiles);
    base_.assign(tiles, 0);
    shell_.assign(tiles, 0);
  }

  // Before a step whose drift speeds are at most the bound set by the last end_step();
  // `reach` is 1 + the contact law's largest reach, `cutoff` the list's.
  void begin_step(double dt, double reach, double cutoff) {
    moved_before_ = moved_;
    step_move_ = dt * next_speed_;
    // No tile prunes before the first step's speeds bound the next one's.
    if (!speed_known_)
      chosen_shell_ = 0;
    else if (fixed_shell_ > 0)
      chosen_shell_ = fixed_shell_;
    else if (steps_ % rechoose_every == 0)
      chosen_shell_ = best_shell(reach, cutoff);
    ++steps_;
  }

  // Whether tile t prunes before its scan, with `wall_move` the largest distance a disk
  // near a wall moved in this step, among the tiles its rows reach.
  bool stale(std::size_t t, double wall_move) const {
    if (shell_[t] == 0) return chosen_shell_ > 0;
    const double moved = moved_before_ - base_[t] + std::max(step_move_, wall_move);
    return !(moved < 0.5 * shell_[t] - margin) || chosen_shell_ == 0;
  }
  // The shell a stale tile prunes to now; 0: it scans every entry instead.
  double shell_now() const { return chosen_shell_; }
  // Tile t's entries are those within reach + shell_now() (none if that is 0: it scans all).
  void pruned(std::size_t t) {
    base_[t] = moved_before_;
    shell_[t] = chosen_shell_;
    if (chosen_shell_ == 0) entries_[t].clear();
    prunes_[t] += chosen_shell_ > 0;  // per tile: tiles prune on several threads
  }
  bool scans_all(std::size_t t) const { return shell_[t] == 0; }
  scratch_vector<std::uint32_t>& entries(std::size_t t) { return entries_[t]; }

  // After the step: the largest distance a disk near a wall moved in it, and the bounds
  // on the next step's drift: the largest squared speed of any disk at it, and the speed
  // its body force adds.
  void end_step(double largest_wall_move, double next_fastest2, double body_speed) {
    const double move = std::max(step_move_, largest_wall_move) * (1 + 1e-9);
    moved_ += move;
    typical_move_ = typical_move_ > 0 ? typical_move_ + (move - typical_move_) / 16 : move;
    next_speed_ = (std::sqrt(next_fastest2) + body_speed) * (1 + 1e-9);
    speed_known_ = true;
  }

  std::size_t bytes() const {
    std::size_t total = (base_.capacity() + shell_.capacity()) * sizeof(double);
    for (const auto& e : entries_) total += e.capacity() * sizeof(std::uint32_t);
    return total;
  }

 private:
  static constexpr std::uint64_t rechoose_every = 16;
  // Far above the round-off of the sums (a run of 1e9 steps keeps `moved` below 1e8 here,
  // where a double resolves 1e-8), far below any shell.
  static constexpr double margin = 1e-7;

  double best_shell(double reach, double cutoff) const {
    const double u = typical_move_;
    if (!(u > 0) || !(cutoff > reach)) return 0;
    // A shell pruned at every step costs at least prune_cost > worth_below: never taken.
    double best = 0, least = worth_below;
    for (int k = 1; k <= shells_weighed; ++k) {
      const double shell = (cutoff - reach) * k / shells_weighed;
      const double kept = ((reach + shell) * (reach + shell) - 1) / (cutoff * cutoff - 1);
      const double c = cost(1, kept, shell, u);
      if (c < least) least = c, best = shell;
    }
    return best;
  }

  double fixed_shell_;
  std::vector<scratch_vector<std::uint32_t>> entries_;  // per tile: the entries it scans
  std::vector<double> base_;   // per tile: `moved` before the step it pruned at
  std::vector<double> shell_;  // per tile: the shell it pruned to; 0: it scans every entry
  double moved_ = 0, moved_before_ = 0;
  double step_move_ = 0;     // the bound on this step's move
  double next_speed_ = 0;    // the bound on the next step's drift speed
  double typical_move_ = 0;  // a running mean of the steps' moves
  double chosen_shell_ = 0;
  bool speed_known_ = false;
  std::uint64_t steps_ = 0;
  std::vector<std::uint64_t> prunes_;  // per tile
};

}  // namespace shaker
