// The fresh start with a planted nucleus (init/initial_state.hpp): n disks without
// overlap and with zero mean x velocity, the band holding its share of them at its
// density ratio.
#include <doctest/doctest.h>

#include <cmath>
#include <cstdint>

#include "shaker/init/initial_state.hpp"

using namespace shaker;

namespace {

// The closest pair's distance (all pairs: the boxes here are small).
double closest_pair(const Particles& p, const Box& box) {
  double closest = 1e300;
  for (std::size_t i = 0; i < p.size(); ++i)
    for (std::size_t j = i + 1; j < p.size(); ++j) {
      double dx = p.x[i] - p.x[j];
      dx -= box.lx * std::round(dx / box.lx);
      closest = std::min(closest, std::hypot(dx, p.y[i] - p.y[j]));
    }
  return closest;
}

}  // namespace

TEST_CASE("a planted nucleus holds the disks of its density ratio, without overlaps") {
  const Box box{400, 20, false};
  for (const double ratio : {0.0, 0.3, 0.7}) {
    const InitialStateSpec spec{.n = 1600, .temperature = 1, .seed = 5, .nucleus = {.width = 100, .density = ratio}};
    const Particles p = initial_state(spec, box);
    REQUIRE(p.size() == 1600);
    std::size_t inside = 0;
    double momentum = 0;
    for (std::size_t i = 0; i < p.size(); ++i) {
      inside += std::abs(p.x[i] - 200) < 50;
      momentum += p.vx[i];
      CHECK(p.y[i] >= 0.5);
      CHECK(p.y[i] <= box.ly - 0.5);
    }
    // The band's density over the rest's: the ratio, to the disks jittered across its
    // edges (a lattice site's room, about one diameter, on each side).
    const double band = double(inside) / 100, rest = double(p.size() - inside) / 300;
    MESSAGE("density ratio " << ratio << ": " << inside << " disks in the band, ratio " << band / rest);
    CHECK(std::abs(band / rest - ratio) < 0.05);
    CHECK(closest_pair(p, box) >= 1 - 1e-9);
    CHECK(std::abs(momentum) < 1e-9);
  }
}
