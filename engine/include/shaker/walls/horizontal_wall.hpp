#pragma once
// A wall is geometry plus a rule. The geometry is a horizontal line y = position with
// a normal pointing into the box; the rule sets the outgoing normal speed.
//
// Collisions with a wall are resolved exactly as for hard disks: a disk found past the
// contact plane after a drift is put where it would be had it left the wall at the
// moment of impact with the rule's speed (for the elastic rule: mirrored position and
// velocity). The kernel touches only the candidates near the wall, never all N.
#include <cstdint>
#include <span>
#include <type_traits>
#include <vector>

#include "shaker/state/particles.hpp"

namespace shaker {

struct WallTally {
  std::uint64_t hits = 0;
  double injected_energy = 0;  // kinetic energy given to the disks (negative if taken)
};

struct WallPlane {
  double position = 0;  // y of the wall
  double normal = 1;    // +1 for a bottom wall, -1 for a top wall

  // Distance from the disk's surface to the wall; negative when past the contact plane.
  double gap(double y) const { return normal * (y - position) - 0.5; }
};

template <class Rule>
struct Wall {
  WallPlane plane;
  Rule rule;

  // Resolves the contacts of the candidate disks after a drift of step `step`.
  void apply(Particles& p, std::span<const std::uint32_t> candidates, std::uint64_t step, WallTally& tally) const {
    for (const std::uint32_t i : candidates) {
      const double g = plane.gap(p.y[i]);
      if (g >= 0) continue;
      const double vn = plane.normal * p.vy[i];
      if (vn >= 0) {  // pushed past the plane while already leaving: only undo the overlap
        p.y[i] = plane.position + plane.normal * (0.5 - g);
        continue;
      }
      const double in = -vn;
      const double out = rule.outgoing_speed(in, p.id[i], step);
      const double since_impact = -g / in;
      p.y[i] = plane.position + plane.normal * (0.5 + out * since_impact);
      p.vy[i] = plane.normal * out;
      ++tally.hits;
      tally.injected_energy += 0.5 * (out * out - in * in);
    }
  }
};

// The absent wall of a scene that is periodic in y (or has only one wall).
struct NoWall {};

template <class W>
inline constexpr bool is_wall = !std::is_same_v<W, NoWall>;

}  // namespace shaker
