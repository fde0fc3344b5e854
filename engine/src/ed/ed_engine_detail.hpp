#pragma once
// What the two halves of the event-driven engine share (ed_engine.cpp: the events;
// ed_engine_state.cpp: construction, saved states, checks): constants and small helpers.
#include <array>
#include <cstddef>
#include <cstdint>
#include <sstream>
#include <stdexcept>

#include "shaker/ed/ed_engine.hpp"

namespace shaker::ed_engine_detail {

using ed::Event;
using ed::never;

inline constexpr std::uint32_t no_disk = ed::CellGrid::none;
// Overlap the checking build and the initial-state check tolerate (round-off of contact).
inline constexpr double overlap_tolerance = 1e-9;
// The clock counts as stalled while it advances by no more than this, relative.
inline constexpr double stall_resolution = 1e-12;

inline constexpr std::size_t bottom = static_cast<std::size_t>(WallSide::bottom);
inline constexpr std::size_t top = static_cast<std::size_t>(WallSide::top);

inline std::array<Wall<AnyWallRule>, 2> walls_of(const EdSettings& s) {
  std::array<Wall<AnyWallRule>, 2> walls;
  walls[bottom] = {WallPlane::bottom_of(s.box), s.bottom_rule};
  walls[top] = {WallPlane::top_of(s.box), s.top_rule};
  return walls;
}

// The flat engine's flights are straight: a gravity given to it would be silently left out.
template <bool falls>
void refuse_gravity_unless(const EdSettings& s) {
  if (!falls && (s.gravity.gx != 0 || s.gravity.gy != 0)) {
    std::ostringstream m;
    m << "gravity (" << s.gravity.gx << ", " << s.gravity.gy << ") needs the falling engine (FallingEdEngine)";
    throw std::invalid_argument(m.str());
  }
}

}  // namespace shaker::ed_engine_detail
