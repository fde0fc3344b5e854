#pragma once
// Settings of the event-driven engine (ed_engine.hpp) and their validation.
#include <cstdint>

#include "shaker/effects/body_force.hpp"
#include "shaker/state/box.hpp"
#include "shaker/walls/wall_rule_registry.hpp"

namespace shaker {

struct EdSettings {
  Box box;
  double restitution = 1;  // alpha, in (0, 1]
  // TC model: a collision of a disk within tc_time of its previous collision is elastic.
  // 1e-5 (time unit sigma sqrt(m / T_wall)): far below the mean free time of every state
  // of the paper (~0.1 to a few, also in the dense cold phase), so only a fraction of
  // order tc_time / mean free time <= 1e-4 of the collisions of a gas are made elastic
  // (Luding & McNamara: results do not depend on tc_time when it is much shorter than the
  // mean free time), and far above the resolution of the clock at t ~ 1e5 (~1e-11), so a
  // collapse is cut after a finite number of events long before the intervals between
  // them are lost in round-off. Measured at the paper's geometry (N = 15360, 1024 x 100,
  // alpha = 0.96, t <= 1000): 1e-5 of the collisions made elastic. A cold dense cluster
  // (alpha = 0.8 under the lid) costs more: there many collisions come in TC bursts, up
  // to ~1 / tc_time per disk and time unit. 0 switches the model off.
  double tc_time = 1e-5;
  // The rules of the walls at y = 0 and y = ly (unused when the box is periodic in y):
  // the paper's box by default.
  AnyWallRule bottom_rule = ThermalRule{.temperature = 1, .rng = {.seed = 1}};
  AnyWallRule top_rule = SpecularRule{};
  // Uniform gravity, in any direction (the tilted table). Only the falling engine
  // (FallingEdEngine) takes one; the flat engine refuses a non-zero gravity, so that a scene
  // without gravity runs the straight-line flights and pays nothing for it.
  UniformGravity gravity{};
  // Smallest cell side (>= 1 diameter). Wider cells mean fewer cell exits and more
  // disks to predict with at each event. At the paper's geometry (N = 15360, one run on a
  // busy machine) sides 1, 1.5, 2, 3 gave 7.8, 5.8, 4.1, 3.1e5 collisions/s (shaker-bench-ed
  // --cell-side): 1 (the narrowest) is the default.
  double cell_side = 1;
  // Test builds: after every event, throw std::runtime_error if a disk involved overlaps a
  // neighbor or a wall by more than 1e-9.
  bool check_overlaps = false;
  // Stall guard: throw std::runtime_error after this many consecutive events in which the
  // clock does not advance by more than 1e-12 relative (a collapse the TC model did not
  // cut). Far above any real burst: at the paper's sizes a window of 1e-12 t holds << 1
  // event.
  std::uint64_t stall_events = 1000000;
};

// Throws std::invalid_argument, in one line naming the value, if a setting is out of range
// (restitution outside (0, 1], negative tc_time, a wall rule's parameter, a box the cells
// do not fit, a gravity that is not finite, ...); returns the settings otherwise.
const EdSettings& validated(const EdSettings& s);

}  // namespace shaker
