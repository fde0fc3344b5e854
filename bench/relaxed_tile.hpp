#pragma once
// The benchmarks' starting states: the steady state takes ~500 time units to form (the
// profiles relax across Ly, whatever Lx), so a narrow box is relaxed once and copies of it
// are laid side by side along x to make wide ones.
#include <cstddef>

#include "shaker/state/box.hpp"
#include "shaker/state/particles.hpp"

namespace shaker::bench {

inline constexpr std::size_t tile_n = 1536;  // disks in the relaxed tile

// `copies` copies of `tile` (a box of width tile_lx) side by side, forces zero.
inline Particles tiled(const Particles& tile, double tile_lx, std::size_t copies) {
  Particles p;
  p.resize(tile.size() * copies);
  for (std::size_t c = 0; c < copies; ++c)
    for (std::size_t i = 0; i < tile.size(); ++i) {
      const std::size_t k = c * tile.size() + i;
      p.x[k] = Box::wrap(tile.x[i], tile_lx) + c * tile_lx;
      p.y[k] = tile.y[i];
      p.vx[k] = tile.vx[i];
      p.vy[k] = tile.vy[i];
    }
  return p;
}

}  // namespace shaker::bench
