#pragma once
// What one tile of a step's sweep found (dem_engine.hpp); joined in tile order, so that
// the step's totals are the same for any number of threads.
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "shaker/sim/ledger.hpp"
#include "shaker/sim/phase_timer.hpp"
#include "shaker/walls/horizontal_wall.hpp"

namespace shaker {

// A cache line of its own: the tile's thread writes it, and a neighbouring tile may be
// another thread's.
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

// Asks for a tally's cache lines in a state to be written (a hint: no effect on results).
inline void fetch_for_writing(const TileTally& tally) {
  const char* line = reinterpret_cast<const char*>(&tally);
  for (std::size_t b = 0; b < sizeof(TileTally); b += 64) __builtin_prefetch(line + b, 1, 3);
}

inline TileTally joined(const std::vector<TileTally>& tiles) {
  TileTally total;
  for (const TileTally& t : tiles) total.join(t);
  return total;
}

// Books a sampled sweep's phase split, scaled up by `every` (the steps per sampled one):
// the tiles' busy thread-seconds, and the time `chunks` threads over `wall` seconds spent
// waiting for each other.
inline void book_sweep(PhaseTimes& times, const std::vector<TileTally>& tiles, std::size_t chunks, double wall,
                       std::uint64_t every) {
  double drift = 0, walls = 0, forces = 0;
  for (const TileTally& t : tiles) drift += t.drift_seconds, walls += t.wall_seconds, forces += t.force_seconds;
  times.integrate += every * drift;
  times.walls += every * walls;
  times.forces += every * forces;
  times.idle += every * std::max(0.0, chunks * wall - drift - walls - forces);
}

}  // namespace shaker
