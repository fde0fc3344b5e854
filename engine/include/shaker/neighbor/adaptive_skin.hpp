#pragma once
// The Verlet skin chosen by the run itself (DemSettings::adapt_skin). A wider skin makes
// list builds rarer and each step's scan of the list longer; where the balance lies
// depends on how fast the fastest disks move per step (the time step, the wall's
// temperature), on how many pairs a wider shell adds (the density) and on whether the
// steps scan every entry or the pruned ones: scanning every entry, at the default dt the
// best fixed skin was 0.5 at n0 = 0.05, 0.15-0.3 at 0.15 and anywhere in 0.15-0.5 at 0.3;
// at dt = 0.016 (matched contacts, t_c = 0.08 at 5 steps) 0.5-1; at dt = 1.3e-4 about 0.1.
// Pruning moves the best skins wider (bench/README.md).
//
// The cost model, per disk and step, for a list of cutoff b + s (b = 1 + contact reach):
//     cost(s) = scan(s) + (build_per_disk + build_per_entry E(s)) * 2 r / s
// in units of one list entry's scan in a step. A build comes every s / (2 r) steps, r
// being the fastest disks' displacement per step: the list was rebuilt when the fastest
// disk had moved s / 2, `steps` steps after the build before. E(s) is the list entries per
// disk:
//   - within the present skin, from the counts of the build: the entries within b of
//     their disk, which no skin changes, and those of the shell's inner and outer half,
//     E going linearly in the shell's area between them;
//   - beyond it, at the disk-weighted pair density of the disks at the build
//     (neighbor/pair_density.hpp), since the shell's own counts do not say what lies
//     beyond it: in a dense layer the pairs crowd at contact, and from a skin of 0.1 its
//     outer half's density, carried outwards, put 3.5 times the entries a skin of 0.3
//     holds.
// scan(s) is E(s) where each step scans every entry. Where the engine prunes its entries
// (pruned_entries.hpp) a step scans those within a shell x of touching, E(x), and prunes
// every x / (2 r) - 1 steps, reading all E(s): per step PrunedEntries' model, the least
// over x of prune_cost E(s) / (x / (2 r) - 1) + E(x), which the engine takes where it is
// under worth_below E(s). Over worth_below, the model is E(s) where pruning starts to pay,
// which is what the threshold says (a listed entry costs more to scan than one in a range):
//     scan(s) = min(E(s), least over x of the pruned model / worth_below).
// The pruned scan grows more slowly with s than E(s) does, so its least lies at wider
// skins, and the whole model can have two minima, one each side of where pruning starts to
// pay.
// The constants are measured (shaker-bench-neighbors, one thread, cell lists): ~3.5 ns per
// entry per step, ~90 ns per disk and ~25 ns per entry a build.
//
// The walls. A disk within the skin of a wall is put through the wall at every step, at
// ~6.5 ns (thin boxes at skins 0.8-1.7, two threads), about two entries' scans: in a box
// 30 diameters high with a dense layer at the lid, a skin of 1.7 makes 15% of the disks
// wall candidates, whose cost grew by 40% of the scan's growth when the skin went from
// 1.2 to 1.7. The candidates per disk W(s) go linearly in the skin between the counts of
// the present skin's inner and outer half (the distance to a flat wall, not an area), at
// the outer half's density beyond it; the model adds wall_per_candidate W(s).
//
// The next skin goes halfway (geometric mean) from the present one towards the least of
// the model, which damps the scatter of one interval's fastest disk. The least is the one
// of the present skin's valley, unless another valley's is cheaper by switch_gain: with two
// minima of nearly one cost, the scatter of the fastest disk would otherwise send the skin
// from one to the other and back. It is a function of the present skin, the interval and
// counts only, so that a run continued from a saved state takes the same skins, and the
// same for any thread count.
#include <algorithm>
#include <cmath>
#include <cstdint>

#include "shaker/neighbor/pruned_entries.hpp"

namespace shaker {

struct AdaptiveSkin {
  // A build's cost per disk and per list entry, in scans of one entry in one step.
  static constexpr double build_per_disk = 26;
  static constexpr double build_per_entry = 7;
  // A wall candidate's cost per step, in the same units.
  static constexpr double wall_per_candidate = 2;
  // At least this many steps between builds: a skin below it rebuilds at nearly every step.
  static constexpr double min_steps_per_build = 2;
  // No narrower than this: a narrower shell lies within the peak of the pair correlation
  // at contact, whose shape the counts of its two halves do not resolve.
  static constexpr double narrowest = 0.1;
  // The model's grid of skins for its least.
  static constexpr int grid = 48;
  // What a build saw: its skin, the steps since the build before, the list entries per
  // disk within `base` (1 + contact reach), in the inner half of the shell beyond (out to
  // base + skin / 2) and in its outer half, the disks' pair density (pair_density.hpp),
  // the engine's DemSettings::prune_shell (< 0 chosen, 0 every entry scanned, > 0 fixed),
  // and the share of the build's entries the steps scan (pairs within a tile are listed
  // once: once_within_tiles.hpp).
  struct Build {
    double skin;
    std::uint64_t steps;
    double base;
    double entries_inside, entries_inner_shell, entries_outer_shell;
    double pair_density;
    double prune_shell = 0;
    double scanned_share = 1;
    // Wall candidates per disk (both walls) within skin / 2 of a wall and in the rest of
    // the skin, at the build.
    double walls_inner = 0, walls_outer = 0;
  };

  // The wall candidates per disk the model expects at skin s.
  static double wall_candidates(const Build& b, double s) {
    const double half = 0.5 * b.skin;
    if (s <= half) return b.walls_inner * s / half;
    return b.walls_inner + b.walls_outer * (s - half) / half;
  }

  // The list entries per disk the model expects at skin s.
  static double entries(const Build& b, double s) {
    // The shell's area out to base + x, over pi.
    auto area = [&](double x) { return (b.base + x) * (b.base + x) - b.base * b.base; };
    const double half = area(0.5 * b.skin), whole = area(b.skin), at = area(s);
    if (at <= half) return b.entries_inside + b.entries_inner_shell * at / half;
    const double within = b.entries_inside + b.entries_inner_shell;
    if (at <= whole) return within + b.entries_outer_shell * (at - half) / (whole - half);
    return within + b.entries_outer_shell + M_PI * b.pair_density * (at - whole);
  }

  // The scan's cost per disk and step at skin s (above).
  static double scan_cost(const Build& b, double rate, double s) { return b.scanned_share * full_scan_cost(b, rate, s); }
  // The same for a list of every entry the build finds (the pruned model is linear in the
  // entries, so a share of them costs that share).
  static double full_scan_cost(const Build& b, double rate, double s) {
    const double e = entries(b, s);
    if (b.prune_shell == 0 || !(rate > 0)) return e;
    auto pruned = [&](double x) {
      return PrunedEntries::cost(e, entries(b, x), x, rate) / PrunedEntries::worth_below;
    };
    if (b.prune_shell > 0) return pruned(std::min(b.prune_shell, s));
    double least = e;
    for (int k = 1; k <= PrunedEntries::shells_weighed; ++k)
      least = std::min(least, pruned(s * k / PrunedEntries::shells_weighed));
    return least;
  }

  // The model's cost per disk and step at skin s, with the fastest disks moving `rate` per step.
  static double cost(const Build& b, double rate, double s) {
    return scan_cost(b, rate, s) + wall_per_candidate * wall_candidates(b, s) +
           (build_per_disk + build_per_entry * entries(b, s)) * 2 * rate / s;
  }

  static double rate(const Build& b) {
    return 0.5 * b.skin / static_cast<double>(std::max<std::uint64_t>(b.steps, 1));
  }

  // The least of the model on [lo, hi] in the valley of the present skin, or in another
  // valley where that is cheaper by switch_gain: the valleys found on a grid of skins,
  // evenly spaced in log s, the least refined by golden-section search between its grid
  // neighbours to a relative 1e-3.
  static constexpr double switch_gain = 0.05;
  static double least(const Build& b, double lo, double hi) {
    if (!(hi > lo)) return lo;
    const double r = rate(b);
    auto at = [&](int k) { return lo * std::pow(hi / lo, static_cast<double>(k) / (grid - 1)); };
    double c[grid];
    int global = 0;
    for (int k = 0; k < grid; ++k) {
      c[k] = cost(b, r, at(k));
      if (c[k] < c[global]) global = k;
    }
    // Downhill from the grid point nearest the present skin.
    int local = static_cast<int>(
        std::lround(std::clamp(std::log(b.skin / lo) / std::log(hi / lo), 0.0, 1.0) * (grid - 1)));
    for (bool moved = true; moved;) {
      moved = false;
      for (const int k : {local - 1, local + 1})
        if (k >= 0 && k < grid && c[k] < c[local]) local = k, moved = true;
    }
    const int k = c[global] < (1 - switch_gain) * c[local] ? global : local;
    const double g = (std::sqrt(5.0) - 1) / 2;
    double a = at(std::max(k - 1, 0)), d = at(std::min(k + 1, grid - 1));
    while (d - a > 1e-3 * d) {
      const double x1 = d - g * (d - a), x2 = a + g * (d - a);
      if (cost(b, r, x1) <= cost(b, r, x2))
        d = x2;
      else
        a = x1;
    }
    return 0.5 * (a + d);
  }

  // The skin for the next list, no wider than `largest` (what the box allows) nor than
  // widest_per_base times b, past which the model's shell has no measurement behind it.
  static constexpr double widest_per_base = 3;
  static double next(const Build& b, double largest) {
    const double hi = std::min(largest, widest_per_base * b.base);
    const double lo = std::min(std::max(2 * min_steps_per_build * rate(b), narrowest), hi);
    return std::clamp(std::sqrt(b.skin * least(b, lo, hi)), lo, hi);
  }
};

}  // namespace shaker
