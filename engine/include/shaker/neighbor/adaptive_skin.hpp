#pragma once
// The Verlet skin chosen by the run itself (DemSettings::adapt_skin). A wider skin makes
// list builds rarer and each step's scan of the list longer; where the balance lies
// depends on how fast the fastest disks move per step, which the time step and the scene
// set: the default skin 0.3 suits the default dt = t_c / 20 with t_c = 0.02, but at
// dt = 0.016 (matched contacts, t_c = 0.08 at 5 steps) it rebuilds every ~4 steps and
// costs 1.4x the best skin.
//
// The cost model, per disk and step, for a list of cutoff b + s (b = 1 + contact reach):
// the scan of the list entries, ~ (b + s)^2, and a build every s / (2 r) steps, where r
// is the fastest disks' displacement per step, each build ~ K (b + s)^2 (its candidates
// and entries), so
//     cost(s) ~ (b + s)^2 (1 + c / s),   c = 2 K r,
// least at s* = (-c + sqrt(c^2 + 8 b c)) / 4 (between sqrt(b c / 2) for small c and b
// for large c). K, the cost of a build against a step's scan per entry, is measured:
// the best skin on the paper's scene at the default setting is 0.3 (61 steps a build).
// r comes from the build just done: the list was rebuilt when the fastest disk had moved
// s / 2, `steps` steps after the build before. The next skin goes halfway (geometric
// mean) from the present one towards s*, which damps the scatter of one interval's
// fastest disk; it is a function of the skin and the interval only, so that a run
// continued from a saved state takes the same skins.
#include <algorithm>
#include <cmath>
#include <cstdint>

namespace shaker {

struct AdaptiveSkin {
  // K above: a build's cost per candidate against a step's scan per list entry.
  static constexpr double build_to_scan_cost = 52;
  // At least this many steps between builds: a skin below it rebuilds at nearly every step.
  static constexpr double min_steps_per_build = 2;

  // The skin for the next list: `skin` the present one, `steps` the steps since the build
  // before, `base` the list's cutoff less the skin (1 + contact reach), `largest` the
  // widest skin the box allows.
  static double next(double skin, std::uint64_t steps, double base, double largest) {
    const double rate = 0.5 * skin / static_cast<double>(std::max<std::uint64_t>(steps, 1));
    const double c = 2 * build_to_scan_cost * rate;
    const double best = (-c + std::sqrt(c * c + 8 * base * c)) / 4;
    const double smallest = 2 * min_steps_per_build * rate;
    return std::clamp(std::sqrt(skin * best), std::min(smallest, largest), largest);
  }
};

}  // namespace shaker
