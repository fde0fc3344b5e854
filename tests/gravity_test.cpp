// Gravity as a composable effect: constant force integrated exactly by velocity Verlet,
// in any direction (the paper's tilted-table generalisation).
#include <doctest/doctest.h>

#include <cmath>
#include <cstdio>

#include "support/small_scenes.hpp"

using namespace shaker;
using namespace shaker::testing;

namespace {
using TiltedBox = DemEngine<LinearSpringDashpot, Wall<SpecularRule>, Wall<SpecularRule>, UniformGravity, all_tallies>;

TiltedBox tilted_box(const SmallScene& s, UniformGravity g) {
  return TiltedBox(s.settings(), s.law(), s.initial(), elastic_bottom(), elastic_top(s.ly), g);
}
}  // namespace

TEST_CASE("a lone disk falls on the exact parabola") {
  SmallScene scene;
  Particles p;
  p.resize(1);
  p.x[0] = 5;
  p.y[0] = 80;
  p.vx[0] = 0.3;
  p.vy[0] = 0.7;
  const UniformGravity g{0.1, -0.5};
  TiltedBox box(scene.settings(), scene.law(), p, elastic_bottom(), elastic_top(scene.ly), g);
  box.run(20000);  // t = 10, before it reaches either wall
  const double t = box.time();
  std::vector<double> vx, vy;
  box.synchronized_velocities(vx, vy);
  const double x = Box::wrap(5 + 0.3 * t + 0.5 * g.gx * t * t, scene.lx);
  CHECK(Box::wrap(box.particles().x[0], scene.lx) == doctest::Approx(x).epsilon(1e-12));
  CHECK(box.particles().y[0] == doctest::Approx(80 + 0.7 * t + 0.5 * g.gy * t * t).epsilon(1e-12));
  CHECK(vx[0] == doctest::Approx(0.3 + g.gx * t).epsilon(1e-12));
  CHECK(vy[0] == doctest::Approx(0.7 + g.gy * t).epsilon(1e-12));
}

TEST_CASE("tilted gravity: P_x grows as N g_x t, and energy with the gravitational potential is conserved") {
  SmallScene scene;
  scene.n = 100;
  scene.lx = 20;
  scene.ly = 50;
  scene.restitution = 1;
  const UniformGravity g{0.02, -0.1};
  auto box = tilted_box(scene, g);
  const double p0 = momentum_x(box);
  // g_x accelerates every disk alike, so the energy relative to the mean x velocity, with
  // the potential of g_y, is conserved.
  auto energy_y = [&] {
    std::vector<double> vx, vy;
    box.synchronized_velocities(vx, vy);
    double k = 0, u = 0, vxm = 0;
    for (double v : vx) vxm += v / vx.size();
    for (std::size_t i = 0; i < vx.size(); ++i) {
      k += 0.5 * ((vx[i] - vxm) * (vx[i] - vxm) + vy[i] * vy[i]);
      u -= g.gy * box.particles().y[i];
    }
    return k + u + box.potential_energy();
  };
  const double e0 = energy_y();
  box.run(200000);
  const double t = box.time();
  const double px = momentum_x(box);
  const double drift = std::abs(energy_y() - e0) / e0;
  std::printf("tilted gravity: P_x %.6f -> %.6f (N g_x t = %.6f), energy drift %.2e, %llu wall hits\n", p0, px,
              scene.n * g.gx * t, drift, (unsigned long long)box.ledger().bottom_wall_hits);
  CHECK(px - p0 == doctest::Approx(scene.n * g.gx * t).epsilon(1e-9));
  CHECK(box.ledger().bottom_wall_hits > 100);
  CHECK(drift < 2e-3);
}
