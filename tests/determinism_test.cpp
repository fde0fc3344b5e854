// Bitwise determinism: the same seed gives the same trajectory for any thread count and
// on every run (counter-based random numbers, fixed-order sums, -ffp-contract=off).
#include <doctest/doctest.h>

#include <cstdio>

#include "shaker/util/digest.hpp"
#include "support/small_scenes.hpp"

using namespace shaker;
using namespace shaker::testing;

namespace {
std::uint64_t digest_after(const SmallScene& scene, int threads, std::uint64_t steps) {
  tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
  auto box = scene.thermal_box();
  box.run(steps);
  return state_digest(box.particles(), box.settings().box, box.steps());
}
}  // namespace

TEST_CASE("same seed, same trajectory for 1, 2, 3 and 8 threads") {
  SmallScene scene;
  // Enough disks for many parallel blocks (grain 1024 particles, 256 disks with neighbors).
  scene.n = 30000;
  scene.lx = 1000;
  scene.ly = 100;
  scene.restitution = 0.9;
  INFO("seed " << scene.seed);
  const std::uint64_t reference = digest_after(scene, 1, 3000);
  for (int threads : {2, 3, 8, 1}) {
    const std::uint64_t d = digest_after(scene, threads, 3000);
    std::printf("threads %d: digest %s\n", threads, hex_digest(d).c_str());
    CHECK_MESSAGE(d == reference, "threads " << threads);
  }
}

TEST_CASE("a different seed gives a different trajectory") {
  SmallScene a, b;
  b.seed = a.seed + 1;
  CHECK(digest_after(a, 2, 2000) != digest_after(b, 2, 2000));
}
