#pragma once
// The disks near each wall, chosen at every list build, and the walls' part of a tile's
// drift. Between builds no disk moves more than skin / 2 plus one step, which the step's
// guard keeps below skin / 2: disks farther than the skin from a wall cannot reach it, so
// a step visits only the candidates (a few per cent of the disks in the paper's box).
#include <cstddef>
#include <cstdint>
#include <numeric>
#include <span>
#include <type_traits>
#include <vector>

#include "shaker/dem/tile_sweep.hpp"
#include "shaker/dem/tile_tally.hpp"
#include "shaker/effects/body_force.hpp"
#include "shaker/state/particles.hpp"
#include "shaker/util/parallel.hpp"
#include "shaker/walls/horizontal_wall.hpp"

namespace shaker {

struct NoCandidates {};

// Disks by tile of the sweep: those of tile t are disks[tile_start[t], tile_start[t + 1]),
// with their positions at the list build beside them (read where the disks' own are in
// cache, the reference arrays are not).
struct TiledDisks {
  std::vector<std::uint32_t> disks, tile_start;
  std::vector<double> x_ref, y_ref;
  std::vector<double> y_before;  // scratch of the walls: each disk's y before the step's drift
  std::span<const std::uint32_t> of_tile(std::size_t t) const {
    return std::span(disks).subspan(tile_start[t], tile_start[t + 1] - tile_start[t]);
  }
  std::size_t bytes() const {
    auto b = [](const auto& v) { return v.capacity() * sizeof(v[0]); };
    return b(disks) + b(tile_start) + b(x_ref) + b(y_ref) + b(y_before);
  }
};

template <DemWall BottomWall, DemWall TopWall>
class WallCandidates {
 public:
  static constexpr bool bottom = is_wall<BottomWall>, top = is_wall<TopWall>, any = bottom || top;

  // At a list build: the disks within `skin` of each wall at the build's positions, tile by
  // tile, counted in one pass and written in place in another.
  void select(const TileSweep& sweep, const std::vector<double>& x_ref, const std::vector<double>& y_ref,
              const BottomWall& bottom_wall, const TopWall& top_wall, double skin) {
    if constexpr (any) {
      // The tiles this process steps (all of them alone): a rank's own (tile_ranks.hpp).
      const std::size_t tiles = sweep.tiles(), first = sweep.first_stepped(), stepped = sweep.stepped();
      auto near = [&](const auto& wall, std::size_t i) { return wall.plane.gap(y_ref[i]) < skin; };
      if constexpr (bottom) bottom_.tile_start.assign(tiles + 1, 0);
      if constexpr (top) top_.tile_start.assign(tiles + 1, 0);
      for_each_block(
          stepped,
          [&](std::size_t b, std::size_t e) {
            for (std::size_t t = first + b; t < first + e; ++t) {
              std::uint32_t near_bottom = 0, near_top = 0;
              for (std::size_t i = sweep.first_disk(t); i < sweep.end_disk(t); ++i) {
                if constexpr (bottom) near_bottom += near(bottom_wall, i);
                if constexpr (top) near_top += near(top_wall, i);
              }
              if constexpr (bottom) bottom_.tile_start[t + 1] = near_bottom;
              if constexpr (top) top_.tile_start[t + 1] = near_top;
            }
          },
          1, 16);
      auto size = [&](TiledDisks& out) {
        std::partial_sum(out.tile_start.begin(), out.tile_start.end(), out.tile_start.begin());
        out.disks.resize(out.tile_start[tiles]);
        out.x_ref.resize(out.disks.size());
        out.y_ref.resize(out.disks.size());
        out.y_before.resize(out.disks.size());
      };
      if constexpr (bottom) size(bottom_);
      if constexpr (top) size(top_);
      auto put = [&](TiledDisks& out, std::uint32_t& k, std::size_t i) {
        out.disks[k] = static_cast<std::uint32_t>(i);
        out.x_ref[k] = x_ref[i];
        out.y_ref[k++] = y_ref[i];
      };
      for_each_block(
          stepped,
          [&](std::size_t b, std::size_t e) {
            for (std::size_t t = first + b; t < first + e; ++t) {
              std::uint32_t k_bottom = bottom ? bottom_.tile_start[t] : 0;
              std::uint32_t k_top = top ? top_.tile_start[t] : 0;
              for (std::size_t i = sweep.first_disk(t); i < sweep.end_disk(t); ++i) {
                if constexpr (bottom)
                  if (near(bottom_wall, i)) put(bottom_, k_bottom, i);
                if constexpr (top)
                  if (near(top_wall, i)) put(top_, k_top, i);
              }
            }
          },
          1, 16);
    }
    // What the adapted skin weighs: the candidates, and those within half the skin.
    count_ = count_inner_ = 0;
    auto count = [&](const auto& wall, const TiledDisks& c) {
      count_ += c.disks.size();
      for (const double y : c.y_ref) count_inner_ += wall.plane.gap(y) < 0.5 * skin;
    };
    if constexpr (bottom) count(bottom_wall, bottom_);
    if constexpr (top) count(top_wall, top_);
  }

  // The walls' part of tile t's step, after its drift: each wall resolves its candidates
  // (tallied in out.bottom, out.top), and the tile's tally gets what the step's bounds
  // need (the largest displacement since the build; with `pruned`, how far and how fast
  // the candidates moved) and the body force's work along the walls' displacement.
  template <class BodyForce>
  void resolve(std::size_t t, Particles& p, const BottomWall& bottom_wall, const TopWall& top_wall,
               std::uint64_t step_number, double step_time, double dt, bool pruned, const BodyForce& body_force,
               TileTally& out) {
    auto resolve_one = [&](const auto& wall, TiledDisks& candidates, WallTally& tally) {
      const auto mine = candidates.of_tile(t);
      // Where the drift started (to the round-off of x += dt v), for the distance moved.
      double* before = candidates.y_before.data() + candidates.tile_start[t];
      if (pruned)
        for (std::size_t k = 0; k < mine.size(); ++k) before[k] = p.y[mine[k]] - dt * p.vy[mine[k]];
      double wall_moved_y = 0;  // the walls' share of the tile's displacement
      if constexpr (has_body_force<BodyForce>)
        for (const std::uint32_t i : mine) wall_moved_y -= p.y[i];
      wall.apply(p, mine, step_number, step_time, tally);
      if constexpr (has_body_force<BodyForce>) {
        for (const std::uint32_t i : mine) wall_moved_y += p.y[i];
        out.body_force_work += body_force.gy * wall_moved_y;
      }
      if (pruned)
        for (std::size_t k = 0; k < mine.size(); ++k) {
          const std::uint32_t i = mine[k];
          const double dx = dt * p.vx[i], dy = p.y[i] - before[k];
          out.wall_move2 = std::max(out.wall_move2, dx * dx + dy * dy);
          out.wall_speed2 = std::max(out.wall_speed2, p.vx[i] * p.vx[i] + p.vy[i] * p.vy[i]);
        }
      for (std::size_t k = candidates.tile_start[t]; k < candidates.tile_start[t + 1]; ++k) {
        const std::uint32_t i = candidates.disks[k];
        const double dx = p.x[i] - candidates.x_ref[k], dy = p.y[i] - candidates.y_ref[k];
        out.wall_largest2 = std::max(out.wall_largest2, dx * dx + dy * dy);
      }
    };
    if constexpr (bottom) resolve_one(bottom_wall, bottom_, out.bottom);
    if constexpr (top) resolve_one(top_wall, top_, out.top);
  }

  // At the build, within the skin and within half of it (adapt_skin's weights), of the
  // stepped tiles.
  std::uint64_t count() const { return count_; }
  std::uint64_t count_inner() const { return count_inner_; }
  std::size_t bytes() const {
    std::size_t total = 0;
    if constexpr (bottom) total += bottom_.bytes();
    if constexpr (top) total += top_.bytes();
    return total;
  }

 private:
  [[no_unique_address]] std::conditional_t<bottom, TiledDisks, NoCandidates> bottom_;
  [[no_unique_address]] std::conditional_t<top, TiledDisks, NoCandidates> top_;
  std::uint64_t count_ = 0, count_inner_ = 0;
};

}  // namespace shaker
