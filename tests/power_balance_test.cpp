// Steady state of the paper's box: the power the thermal wall injects balances the power
// the contacts dissipate, within the statistical error of the run.
#include <doctest/doctest.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "support/small_scenes.hpp"
#include "support/statistics.hpp"

using namespace shaker;
using namespace shaker::testing;

TEST_CASE("injected power balances dissipated power in the steady state") {
  SmallScene scene;  // Lx = 20, Ly = 100, N = 300 (n0 = 0.15), q = 0.02
  scene.restitution = 0.96;
  scene.steps_per_contact = 20;
  INFO("seed " << scene.seed);
  auto box = scene.thermal_box();
  const double dt = box.settings().dt;
  box.run(static_cast<std::uint64_t>(std::llround(500 / dt)));  // relax from T = 1

  // Blocks of 400 time units, longer than the temperature's slow wander (docs/physics.md).
  const int blocks = 6;
  const double block_time = 400;
  std::vector<double> in(blocks), out(blocks), diff(blocks);
  for (int b = 0; b < blocks; ++b) {
    const Ledger start = box.ledger();
    box.run(static_cast<std::uint64_t>(std::llround(block_time / dt)));
    const Ledger& end = box.ledger();
    in[b] = (end.bottom_wall_injected - start.bottom_wall_injected) / block_time;
    out[b] = (end.pairs.dissipated_energy - start.pairs.dissipated_energy) / block_time;
    diff[b] = in[b] - out[b];
  }
  const double mean_in = mean_err(in).mean, mean_out = mean_err(out).mean;
  const auto [mean_diff, error] = mean_err(diff);  // over the blocks
  std::printf("injected %.5f, dissipated %.5f, difference %.2e +- %.2e (%d blocks of %g)\n", mean_in, mean_out,
              mean_diff, error, blocks, block_time);
  CHECK(mean_in > 0.01);
  // Three standard errors, plus the ledger's second-order bias (conservation_test:
  // below 1% of the dissipated power at t_c / dt = 20).
  CHECK(std::abs(mean_diff) < 3 * error + 1e-2 * mean_out);
}
