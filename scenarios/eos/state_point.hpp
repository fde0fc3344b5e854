#pragma once
// One state point of an equation-of-state sweep: the paper's tall narrow box (periodic x,
// thermal bottom, elastic top) at one density, dissipation and seed, run serially for a
// transient and a measurement, both counted in collisions per disk, and measured in
// memory: p_xx (kinetic and collisional), the top wall's pressure p_yy, T, Tx, Ty, the
// collision rate, the height profiles, the spread over blocks, whether it was stationary,
// whether it stayed homogeneous along x and, for hard disks, whether it collapsed.
#include <algorithm>
#include <cstdint>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

#include "common/scene_options.hpp"

namespace shaker::eos {

struct PointPlan {
  double transient_collisions = 200;     // per disk, before measuring
  double measured_collisions = 2000;     // per disk, measured
  double block = 1000;                   // time units per block (the error within one run; at least 4)
  double sample_every = 1;               // of the kinetic parts and rho(x)
  double x_bin = 2;                      // of rho(x), for the homogeneity check
  // The precision target: past measured_collisions a point goes on measuring until the
  // standard error of p_xx over its blocks is within this share of p_xx (0: none), up to
  // max_collisions per disk (0: 20 x measured_collisions; never below measured_collisions).
  double pxx_error = 0.01;
  double max_collisions = 0;
  double collision_cap() const {
    return std::max(measured_collisions, max_collisions > 0 ? max_collisions : 20 * measured_collisions);
  }
};

struct PointResult {
  double n0 = 0, q = 0;
  std::uint64_t seed = 0;
  std::size_t disks = 0;
  double measured_time = 0, collisions_per_disk = 0;
  double temperature = 0, temperature_x = 0, temperature_y = 0;
  double pxx = 0, pxx_kinetic = 0, pxx_collisional = 0, pyy_top = 0;
  double collision_rate = 0;  // 2 N_coll / (N t)
  // Standard errors of T and p_xx from the blocks of this run (an underestimate when the
  // blocks are shorter than the temperature's slow wander; the sweep's errors come from
  // the seeds).
  double temperature_block_error = 0, pxx_block_error = 0;
  int blocks = 0;
  // The second half of the blocks against the first: relative change of T and its error.
  double drift = 0, drift_error = 0;
  bool stationary = true;
  // Mean correlation of the x profiles of rho of consecutive blocks: ~0 for a homogeneous
  // gas (blocks far longer than its fluctuations), near 1 for a persistent inhomogeneity.
  double profile_correlation = 0;
  bool homogeneous = true;
  // Event-driven: the share of collisions the TC model made elastic. Above
  // max_share_made_elastic the gas is in inelastic collapse: the point stops measuring,
  // and its figures are the TC model's, not those of inelastic hard disks.
  double share_made_elastic = 0;
  bool collapsed = false;
  // With a precision target: whether p_xx's block error reached it before the cap.
  bool pxx_error_reached = true;
  std::vector<double> density_profile, temperature_profile;  // along y, bins of one diameter
  double wall_seconds = 0;
};

// Above this correlation a point is flagged as phase-separated along x.
inline constexpr double inhomogeneity_threshold = 0.5;

// Above this share of collisions made elastic (after 1000 collisions) a point has
// collapsed (the sweep's hard cases: q = 0.02 at n0 = 0.3 in the Ly = 100 box).
inline constexpr double max_share_made_elastic = 0.01;

// A point given up because the sweep was asked to stop: it has no result, and a resumed
// sweep runs it again.
struct PointAbandoned : std::runtime_error {
  PointAbandoned() : std::runtime_error("point abandoned") {}
};

// Runs the point `o` describes (o.n0, o.q, o.seed, o.engine, the box and contact flags) on
// the calling thread. Throws on a bad setting or a failed run, and PointAbandoned once
// `abandon()` (asked between samples) is true.
PointResult run_state_point(const SceneOptions& o, const PointPlan& plan,
                            const std::function<bool()>& abandon = [] { return false; });

}  // namespace shaker::eos
