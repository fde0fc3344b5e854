#pragma once
// The DEM's own watchdog messages (sim/watchdog.hpp): a disk too fast for the time step,
// and a pair overlapping past the limit. Reached only when the run stops, so they search
// the disks for the culprit instead of carrying it through the step.
#include <cmath>
#include <cstdint>
#include <sstream>

#include "shaker/neighbor/neighbor_list.hpp"
#include "shaker/sim/watchdog.hpp"
#include "shaker/state/box.hpp"
#include "shaker/state/particles.hpp"

namespace shaker {

[[noreturn]] inline void throw_too_fast(const Particles& p, double dt, double fastest, double overlap_limit,
                                        std::uint64_t step, double time) {
  std::size_t k = 0;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (std::hypot(p.vx[i], p.vy[i]) > std::hypot(p.vx[k], p.vy[k])) k = i;
  std::ostringstream m;
  m << watchdog_where(step, time) << "disk " << p.id[k] << " moves " << dt * fastest
    << " diameters in one step (speed " << fastest << "), more than (1 - overlap limit) / 2 = "
    << 0.5 * (1 - overlap_limit) << ": disks could pass through each other unseen; the time step is too long";
  throw WatchdogError(m.str());
}

// Names the most overlapping listed pair.
[[noreturn]] inline void throw_overlap(const Particles& p, const Box& box, const NeighborList& list,
                                       double overlap_limit, std::uint64_t step, double time) {
  double worst = 1;
  std::uint32_t wi = 0, wj = 0;
  for (std::uint32_t i = 0; i < p.size(); ++i)
    for (std::uint32_t m = list.offsets[i]; m < list.offsets[i + 1]; ++m) {
      const std::uint32_t j = list.neighbors[m];
      const double r = std::sqrt(squared_distance(p, box, i, j));
      if (r < worst) worst = r, wi = i, wj = j;
    }
  std::ostringstream m;
  m << watchdog_where(step, time) << "disks " << p.id[wi] << " and " << p.id[wj] << " overlap by " << 1 - worst
    << " diameters, past the limit " << overlap_limit << " (relative speed "
    << std::hypot(p.vx[wi] - p.vx[wj], p.vy[wi] - p.vy[wj]) << "): the contact is too soft for these speeds";
  throw WatchdogError(m.str());
}

}  // namespace shaker
