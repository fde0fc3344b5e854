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
  const double mechanical0 = kinetic_energy(box) + box.potential_energy();
  box.run(200000);
  const double t = box.time();
  const double px = momentum_x(box);
  const double drift = std::abs(energy_y() - e0) / e0;
  std::printf("tilted gravity: P_x %.6f -> %.6f (N g_x t = %.6f), energy drift %.2e, %llu wall hits\n", p0, px,
              scene.n * g.gx * t, drift, (unsigned long long)box.ledger().bottom_wall_hits);
  CHECK(px - p0 == doctest::Approx(scene.n * g.gx * t).epsilon(1e-9));
  CHECK(box.ledger().bottom_wall_hits > 100);
  CHECK(drift < 2e-3);
  // The ledger's books: the kinetic and spring energy changed by the work of gravity (the
  // walls are elastic and the contacts conservative).
  const Ledger& l = box.ledger();
  const double books = mechanical0 + l.bottom_wall_injected + l.top_wall_injected - l.pairs.dissipated_energy +
                       l.body_force_work;
  const double mechanical = kinetic_energy(box) + box.potential_energy();
  std::printf("tilted gravity: work of gravity %.4f, books off by %.2e of the energy\n", l.body_force_work,
              std::abs(mechanical - books) / mechanical0);
  CHECK(std::abs(l.body_force_work) > 0.1 * mechanical0);
  CHECK(std::abs(mechanical - books) < 2e-3 * mechanical0);
}

// With x periodic, frictionless disks and walls that keep the tangential velocity (the
// thermal wall draws only the normal speed), a gravity along x is a Galilean boost: in the
// frame falling with it, x' = x - g_x t^2 / 2, the run is the flat table's, disk for disk.
// The tilted table along x then separates exactly as the flat one does (docs/scenes.md).
TEST_CASE("along the periodic x, gravity is a boost: in the falling frame the thermal box is the flat one") {
  using TiltedThermalBox =
      DemEngine<LinearSpringDashpot, Wall<ThermalRule>, Wall<SpecularRule>, UniformGravity, all_tallies>;
  SmallScene scene;
  scene.n = 1000, scene.lx = 100, scene.ly = 20;
  const UniformGravity g{0.05, 0};
  ThermalBox flat = scene.thermal_box();
  TiltedThermalBox tilted(scene.settings(), scene.law(), scene.initial(),
                          thermal_bottom(scene.wall_temperature, scene.seed), elastic_top(scene.ly), g);
  // Short enough that the gas's chaos has not grown the round-off of x - g t^2 / 2 far:
  // the difference starts at 1e-12 and grows tenfold every 0.3 time units (1e-2 by t = 3).
  flat.run(2000);
  tilted.run(2000);  // t = 1
  const double t = tilted.time();
  REQUIRE(t == flat.time());
  REQUIRE(tilted.ledger().bottom_wall_hits > 30);
  CHECK(tilted.ledger().bottom_wall_hits == flat.ledger().bottom_wall_hits);
  std::vector<double> fvx, fvy, tvx, tvy;
  flat.synchronized_velocities(fvx, fvy);
  tilted.synchronized_velocities(tvx, tvy);
  const Particles &a = flat.particles(), &b = tilted.particles();
  std::vector<std::size_t> index_of(a.size());
  for (std::size_t i = 0; i < b.size(); ++i) index_of[b.id[i]] = i;
  double worst = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    const std::size_t k = index_of[a.id[i]];
    double dx = b.x[k] - 0.5 * g.gx * t * t - a.x[i];
    dx -= scene.lx * std::round(dx / scene.lx);
    worst = std::max({worst, std::abs(dx), std::abs(b.y[k] - a.y[i]), std::abs(tvx[k] - g.gx * t - fvx[i]),
                      std::abs(tvy[k] - fvy[i])});
  }
  std::printf("falling frame against the flat box at t = %g: largest difference %.2e\n", t, worst);
  CHECK(worst < 1e-6);
}
