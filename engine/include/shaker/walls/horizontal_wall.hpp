#pragma once
// A wall is geometry plus a rule, the same in both engines. The geometry is a horizontal
// line y = position with a normal pointing into the box; the rule (wall_rules.hpp) sets
// the outgoing normal speed.
//
// Collisions with a wall are resolved exactly as for hard disks. The event-driven engine
// meets each at its time; the DEM finds a disk past the contact plane after a drift and
// puts it where it would be had it left the wall at the moment of impact with the rule's
// speed (for the elastic rule: mirrored position and velocity). The DEM's kernel touches
// only the candidates near the wall, never all N.
#include <concepts>
#include <cstdint>
#include <span>
#include <type_traits>
#include <variant>

#include "shaker/state/box.hpp"
#include "shaker/state/particles.hpp"
#include "shaker/walls/wall_rules.hpp"

namespace shaker {

struct WallTally {
  std::uint64_t hits = 0;
  double injected_energy = 0;  // kinetic energy given to the disks (negative if taken)
  double impulse = 0;          // normal momentum given to the disks, into the box

  WallTally& operator+=(const WallTally& o) {
    hits += o.hits;
    injected_energy += o.injected_energy;
    impulse += o.impulse;
    return *this;
  }
};

struct WallPlane {
  double position = 0;  // y of the wall
  double normal = 1;    // +1 for a bottom wall, -1 for a top wall

  // The walls of the box: y = 0 below, y = ly above.
  static WallPlane bottom_of(const Box&) { return {.position = 0, .normal = 1}; }
  static WallPlane top_of(const Box& box) { return {.position = box.ly, .normal = -1}; }

  // Where a disk's centre is when it touches the wall.
  double contact() const { return position + normal * 0.5; }
  // Distance from the disk's surface to the wall; negative when past the contact plane.
  double gap(double y) const { return normal * (y - position) - 0.5; }
};

template <class Rule>
struct Wall {
  WallPlane plane;
  Rule rule;

  double outgoing_speed(const WallHit& hit) const {
    if constexpr (requires { rule.index(); })  // a std::variant of rules (AnyWallRule)
      return std::visit([&](const auto& r) { return r.outgoing_speed(hit); }, rule);
    else
      return rule.outgoing_speed(hit);
  }

  // Resolves the contacts of the candidate disks after the drift of step `step`, which
  // ended at `time`.
  void apply(Particles& p, std::span<const std::uint32_t> candidates, std::uint64_t step, double time,
             WallTally& tally) const {
    for (const std::uint32_t i : candidates) {
      const double g = plane.gap(p.y[i]);
      if (g >= 0) continue;
      const double vn = plane.normal * p.vy[i];
      if (vn >= 0) {  // pushed past the plane while already leaving: only undo the overlap
        p.y[i] = plane.position + plane.normal * (0.5 - g);
        continue;
      }
      const double in = -vn;
      const double since_impact = -g / in;
      const double out = outgoing_speed({.incoming = in, .id = p.id[i], .counter = step, .time = time - since_impact});
      p.y[i] = plane.position + plane.normal * (0.5 + out * since_impact);
      p.vy[i] = plane.normal * out;
      ++tally.hits;
      tally.injected_energy += 0.5 * (out * out - in * in);
      tally.impulse += out + in;
    }
  }
};

// The absent wall of a scene that is periodic in y (or has only one wall).
struct NoWall {};

template <class W>
inline constexpr bool is_wall = !std::is_same_v<W, NoWall>;

// A side of the DEM's box: no wall, or a wall with one rule known at compile time.
template <class W>
concept DemWall = !is_wall<W> || (std::same_as<W, Wall<decltype(W::rule)>> && WallRule<decltype(W::rule)>);

}  // namespace shaker
