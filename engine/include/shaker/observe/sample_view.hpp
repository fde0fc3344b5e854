#pragma once
// What an observer sees at a sampling time: positions, velocities at that time (not at the
// half step), the box, and the run's cumulative ledger.
#include <span>

#include "shaker/sim/ledger.hpp"
#include "shaker/state/box.hpp"
#include "shaker/state/particles.hpp"

namespace shaker {

struct SampleView {
  const Particles& particles;
  std::span<const double> vx, vy;  // synchronized velocities, same order as particles
  const Box& box;
  const Ledger& ledger;
  bool in_window;  // t >= t_equil: the sample counts towards time averages
};

}  // namespace shaker
