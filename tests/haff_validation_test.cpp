// Validation: homogeneous cooling of inelastic disks follows Haff's law,
//   T(t) = T0 / (1 + t / tau)^2,   1 / tau = (1 - alpha^2) n g2 sqrt(pi T0) / 2,
// with the Enskog collision frequency of hard disks, omega = 2 n g2 sqrt(pi T) (each
// collision counted for both partners), and Henderson's contact value
// g2 = (1 - 7 phi / 16) / (1 - phi)^2 (Mol. Phys. 30, 971 (1975)). Derivation: a collision
// loses (1 - alpha^2) (g.n)^2 / 4, whose collision-weighted mean is (1 - alpha^2) T for a
// Maxwellian, so dT/dt = -(1 - alpha^2) omega T / 2 (Haff, J. Fluid Mech. 134, 401 (1983);
// Brilliantov & Poschel, Kinetic Theory of Granular Gases, ch. 6).
//
// Both engines start from the same elastic equilibrium (so the pair structure is that of
// the gas, not of the lattice start) and are followed to t = tau, where T = T0 / 4, before
// the clustering instability of this box. Agreement with Haff within 3% is asked of each
// engine up to t = tau / 2, and between the engines within their combined statistical
// error plus 1% for the softness of the DEM's disks, at every time.
#include <doctest/doctest.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "shaker/ed/ed_engine.hpp"
#include "support/small_scenes.hpp"
#include "support/statistics.hpp"
#include "support/validation_table.hpp"

using namespace shaker;
using namespace shaker::testing;

namespace {

constexpr double alpha = 0.9;

template <class Engine>
double temperature(const Engine& e) {
  std::vector<double> vx, vy;
  e.synchronized_velocities(vx, vy);
  double mx = 0, my = 0, k = 0;
  for (std::size_t i = 0; i < vx.size(); ++i) mx += vx[i] / vx.size(), my += vy[i] / vx.size();
  for (std::size_t i = 0; i < vx.size(); ++i) k += 0.5 * ((vx[i] - mx) * (vx[i] - mx) + (vy[i] - my) * (vy[i] - my));
  return k / vx.size();
}

// The state after an elastic run of t_equilibrate, as a new initial state (x wrapped).
Particles equilibrated(const SmallScene& scene, double t_equilibrate) {
  const Box box{scene.lx, scene.ly, true};
  EdSettings s{box, 1.0};
  EdEngine e(s, scene.initial(true));
  e.advance_to(t_equilibrate);
  return e.particles();
}

}  // namespace

TEST_CASE("homogeneous cooling: both engines follow Haff's law with the Enskog frequency") {
  const std::vector<double> times{2, 5, 10, 20, 40};
  const int seeds = 4;
  SmallScene scene;
  scene.n = 8000;
  scene.lx = scene.ly = 250;  // area fraction 0.1
  scene.restitution = alpha;
  const double n = scene.n / (scene.lx * scene.ly), phi = M_PI / 4 * n;
  const double g2 = henderson_g2(phi);

  // T / T_Haff at each time, one value per seed.
  std::vector<std::vector<double>> ed_ratio(times.size()), dem_ratio(times.size());
  for (int seed = 1; seed <= seeds; ++seed) {
    scene.seed = seed;
    INFO("seed " << seed);
    const Particles start = equilibrated(scene, 20);
    EdEngine ed(EdSettings{Box{scene.lx, scene.ly, true}, alpha}, start);
    PeriodicBox dem(scene.settings(true), scene.law(), start);
    const double t0 = temperature(ed);
    const double inv_tau = (1 - alpha * alpha) * n * g2 * std::sqrt(M_PI * t0) / 2;
    for (std::size_t k = 0; k < times.size(); ++k) {
      ed.advance_to(times[k]);
      dem.advance_to(times[k]);
      const double haff = t0 / std::pow(1 + times[k] * inv_tau, 2);
      ed_ratio[k].push_back(temperature(ed) / haff);
      dem_ratio[k].push_back(temperature(dem) / haff);
    }
    if (seed == 1) std::printf("phi = %.3f, g2 = %.4f, T0 = %.4f, tau = %.2f\n", phi, g2, t0, 1 / inv_tau);
  }
  std::vector<ValidationRow> rows;
  for (std::size_t k = 0; k < times.size(); ++k) {
    // Means over seeds and their standard errors.
    const MeanErr e = mean_err(ed_ratio[k]), d = mean_err(dem_ratio[k]);
    rows.push_back({"T / T_Haff at t = " + std::to_string(int(times[k])), e.mean, e.err, d.mean, d.err, 1});
    // Haff's law holds early on; by t = tau velocity correlations slow the cooling by a few
    // percent (printed, not judged).
    if (times[k] <= 20) {
      CHECK(std::abs(e.mean - 1) < 0.03);
      CHECK(std::abs(d.mean - 1) < 0.03);
    }
    // Soft disks (t_c = 0.01) collide as slightly smaller hard disks: 1% allowance.
    CHECK(std::abs(e.mean - d.mean) < 3 * std::hypot(e.err, d.err) + 0.01);
  }
  report_validation("haff_cooling", rows);
}
