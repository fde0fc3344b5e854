// Validation: ELASTIC disks (restitution 1) reach the hard-disk equilibrium in both engines.
//
// 1. Equation of state in a fully periodic box at area fractions phi = 0.1, 0.25, 0.4:
//    Z = p_xx / (n T) against Henderson's hard-disk equation of state (D. Henderson,
//    Mol. Phys. 30, 971 (1975)),
//      Z = 1 + 2 phi g2(phi),   g2 = (1 - 7 phi / 16) / (1 - phi)^2,   phi = pi n / 4,
//    with T = <|v - u|^2> / 2 per disk (u the mean velocity: the frame of the system, as
//    docs/physics.md uses; initial_state zeroes P_x but not P_y, so the periodic gas drifts
//    along y by ~1 / sqrt(N)) and p_xx as docs/physics.md defines it: [sum_i vx_i^2 (sampled)
//    + collisional virial] / (Lx Ly), the virial from the Ledger (virial_xx_time_integral
//    over the window / elapsed time). Henderson's formula is good to ~0.1-0.5% up to
//    phi = 0.4; Luding's corrected contact value (S. Luding, Phys. Rev. E 63, 042201
//    (2001)), g4 = g2 - phi^3 / (2^7 (1 - phi)^4), is printed beside it for reference.
//    The ED engine must agree with Henderson within max(3 sigma, 0.5%).
//
//    Soft disks: a linear spring of stiffness k (k = (pi / t_c)^2 / 2 for reduced mass 1/2)
//    is, to first order in its softness, a hard disk of the Barker-Henderson diameter
//      d = 1 - integral_0^inf exp(-k x^2 / 2T) dx = 1 - t_c sqrt(T / pi)
//    (Barker & Henderson, J. Chem. Phys. 47, 4714 (1967); Hansen & McDonald, Theory of
//    Simple Liquids, ch. 5), so Z_DEM(phi) = Z_HS(phi d^2): the DEM's pressure is LOWER
//    than the hard disks', by a relative amount of order t_c sqrt(T) / sigma (the time a
//    contact lasts over the time to cross a diameter), not of order t_c / mean free time.
//    At phi = 0.4 and t_c = 0.01 that is -1.5%. The DEM is run at t_c = 0.01 and 0.005
//    (20 steps per contact) and checked three ways: against Henderson at phi d^2 within
//    max(3 sigma, 0.5%) plus a soft-disk allowance of 25% of the first-order shift (for
//    the higher orders in the softness, multi-disk contacts and the time step; here the
//    residuals stay within 1.5 error bars, an earlier N = 2000 run at phi = 0.4,
//    t_c = 0.01 gave ~10% of the shift); its deviation from ED against the first-order
//    shift within 3 sigma plus the same allowance; and at phi = 0.4, where the shift is
//    many error bars, DEM / ED - 1 must halve within 3 sigma when t_c is halved (at
//    phi = 0.25 and 0.1 the ratio is printed only: the shrink is 2.5 and 0.2 error bars
//    there).
//    Equipartition: Tx = Ty within 3 sigma, every run.
//
// 2. Maxwell distribution: the velocity components of snapshots 5 mean free times apart
//    (in the frame of the system, each run's divided by the square root of its measured
//    T) pass a Kolmogorov-Smirnov test against the unit Gaussian (p > 1e-3; the variance is
//    estimated, so the test is conservative), and the same sample must fail against
//    variance 1.1 T (p < 1e-6: the test has power); the excess kurtosis
//    <v^4> / (3 <v^2>^2) - 1 is zero within 3 sigma (sigma from the snapshot-to-snapshot
//    spread). Both engines, every area fraction.
//
// 3. Elastic walls (DEM: Wall<SpecularRule> at bottom and top, SmallScene::elastic_box();
//    ED: an elastic bottom_rule) in a box 40 high, phi = 0.25: the temperature of the
//    lower and upper halves agree within 3 sigma (no gradient), the density of each half
//    is N / (Lx Ly) within 3 sigma, every disk stays between the walls (so the mean density
//    is N / (Lx Ly) exactly), and the temperature over the last 10 snapshots equals the
//    one over the first 10 (ED: to round-off; DEM: within 1e-3, its energy walk): elastic
//    walls neither heat nor cool. sigma is the seed-to-seed spread (the halves exchange
//    heat and mass slowly, so blocks of one run are not independent). The power of the
//    checks is shown on a control, the same ED box with a thermal bottom wall at 1.5 T,
//    whose gradient, lower-half density and drift they must flag. p_yy from the wall
//    momentum transfer is not measured.
//
// Error bars of 1 and 2: each run (seed) is split into blocks of 25 mean free times; sigma is the
// larger of the block estimate and the seed-to-seed estimate (the seed estimate guards
// against correlated blocks). Seeds are fixed and printed. Times are in units of the
// Enskog mean free time t_mf = 1 / (2 n g2 sqrt(pi T)) at T = 1.
#include <doctest/doctest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "shaker/ed/ed_engine.hpp"
#include "shaker/sim/phase_timer.hpp"
#include "support/small_scenes.hpp"
#include "support/statistics.hpp"
#include "support/validation_table.hpp"

using namespace shaker;
using namespace shaker::testing;

namespace {

double henderson_z(double phi) { return 1 + 2 * phi * henderson_g2(phi); }
double luding_z(double phi) {
  return 1 + 2 * phi * (henderson_g2(phi) - std::pow(phi, 3) / (128 * std::pow(1 - phi, 4)));
}
// Enskog mean free time of hard disks at temperature 1.
double mean_free_time(double phi) { return 1 / (2 * (4 * phi / M_PI) * henderson_g2(phi) * std::sqrt(M_PI)); }
// Barker-Henderson diameter of the linear spring with contact time t_c at temperature T.
double bh_diameter(double contact_time, double temperature) { return 1 - contact_time * std::sqrt(temperature / M_PI); }

// Per-block values of several runs: mean, and the larger of the block and seed errors.
struct Blocked {
  std::vector<std::vector<double>> runs;
  MeanErr stats() const {
    std::vector<double> all, per_run;
    for (const auto& r : runs) {
      all.insert(all.end(), r.begin(), r.end());
      per_run.push_back(mean_err(r).mean);
    }
    const MeanErr b = mean_err(all), s = mean_err(per_run);
    return {b.mean, std::max(b.err, s.err)};
  }
};

// Velocity components of a set of snapshots, in units of sqrt(T) of their run.
struct VelocityPool {
  std::vector<double> u;
  std::vector<double> snapshot_kurtosis;
};
double excess_kurtosis(const double* u, std::size_t n) {
  double m2 = 0, m4 = 0;
  for (std::size_t i = 0; i < n; ++i) m2 += u[i] * u[i] / n, m4 += u[i] * u[i] * u[i] * u[i] / n;
  return m4 / (3 * m2 * m2) - 1;
}

struct Plan {
  double t_mf = 1;          // time unit of the plan
  double equilibrate = 20;  // t_mf, from the lattice start
  int blocks = 6;
  double block = 25;            // t_mf
  int samples_per_block = 100;  // of the kinetic part, equally spaced
  int snapshot_every = 20;      // samples between velocity snapshots (5 t_mf)
};

struct EquilibriumRun {
  std::vector<double> z, anisotropy;  // per block: p_xx / (n T), (Tx - Ty) / T
  double temperature = 0;
};

// Equilibrates, then measures p_xx per block and collects velocity snapshots.
template <class Engine>
EquilibriumRun measure_equilibrium(Engine& e, double area, const Plan& plan, VelocityPool& pool) {
  const std::size_t n = e.particles().size();
  const double t0 = plan.equilibrate * plan.t_mf;
  const double dt = plan.block * plan.t_mf / plan.samples_per_block;
  e.advance_to(t0);
  EquilibriumRun run;
  std::vector<double> vx, vy, snapshots;
  int sample = 0;
  for (int b = 0; b < plan.blocks; ++b) {
    const double virial0 = e.ledger().pairs.virial_xx_time_integral, time0 = e.time();
    double sx = 0, sy = 0;
    for (int k = 0; k < plan.samples_per_block; ++k) {
      e.advance_to(t0 + ++sample * dt);
      e.synchronized_velocities(vx, vy);
      // In the frame of the system: initial_state zeroes P_x only, so a periodic box
      // drifts along y with the conserved P_y / N (~ 1 / sqrt(N)).
      double mx = 0, my = 0;
      for (std::size_t i = 0; i < n; ++i) mx += vx[i] / n, my += vy[i] / n;
      double qx = 0, qy = 0;
      for (std::size_t i = 0; i < n; ++i) {
        vx[i] -= mx;
        vy[i] -= my;
        qx += vx[i] * vx[i], qy += vy[i] * vy[i];
      }
      sx += qx / plan.samples_per_block, sy += qy / plan.samples_per_block;
      if (sample % plan.snapshot_every == 0) {
        snapshots.insert(snapshots.end(), vx.begin(), vx.end());
        snapshots.insert(snapshots.end(), vy.begin(), vy.end());
      }
    }
    const double virial = (e.ledger().pairs.virial_xx_time_integral - virial0) / (e.time() - time0);
    const double p_xx = (sx + virial) / area;
    const double temperature = (sx + sy) / (2 * n);
    run.z.push_back(p_xx / (n / area * temperature));
    run.anisotropy.push_back((sx - sy) / n / temperature);
    run.temperature += temperature / plan.blocks;
  }
  const double scale = 1 / std::sqrt(run.temperature);
  for (double& v : snapshots) v *= scale;
  for (std::size_t s = 0; s < snapshots.size(); s += 2 * n)
    pool.snapshot_kurtosis.push_back(excess_kurtosis(snapshots.data() + s, 2 * n));
  pool.u.insert(pool.u.end(), snapshots.begin(), snapshots.end());
  return run;
}

struct EngineResult {
  std::string name;
  double contact_time = 0;  // 0 for ED
  MeanErr z, anisotropy;
  double temperature = 0;
  // Maxwell checks
  std::size_t samples = 0;
  double ks_d = 0, ks_p = 0, ks_p_wide = 0;
  MeanErr kurtosis;
};

template <class MakeEngine>
EngineResult run_engine(const char* name, double contact_time, const std::vector<std::uint64_t>& seeds, double area,
                        const Plan& plan, MakeEngine make) {
  EngineResult r;
  r.name = name;
  r.contact_time = contact_time;
  Blocked z, aniso;
  VelocityPool pool;
  for (std::uint64_t seed : seeds) {
    auto engine = make(seed);
    const EquilibriumRun run = measure_equilibrium(engine, area, plan, pool);
    z.runs.push_back(run.z);
    aniso.runs.push_back(run.anisotropy);
    r.temperature += run.temperature / seeds.size();
  }
  r.z = z.stats();
  r.anisotropy = aniso.stats();
  std::sort(pool.u.begin(), pool.u.end());
  r.samples = pool.u.size();
  const KsResult ks = ks_test_sorted(pool.u, GaussianCdf(1.0));
  r.ks_d = ks.d;
  r.ks_p = ks.p;
  r.ks_p_wide = ks_test_sorted(pool.u, GaussianCdf(1.1)).p;
  r.kurtosis = {excess_kurtosis(pool.u.data(), pool.u.size()), mean_err(pool.snapshot_kurtosis).err};
  return r;
}

std::string seed_list(const std::vector<std::uint64_t>& seeds) {
  std::string s;
  for (auto x : seeds) {
    if (!s.empty()) s += ',';
    s += std::to_string(x);
  }
  return s;
}

}  // namespace

TEST_CASE("elastic disks: hard-disk equation of state, equipartition and Maxwell distribution in both engines") {
  const auto start = std::chrono::steady_clock::now();
  const std::size_t n = 3000;
  const std::vector<double> fractions{0.1, 0.25, 0.4};
  const std::vector<std::uint64_t> ed_seeds{1, 2, 3, 4, 5, 6}, dem_seeds_coarse{11, 12, 13, 14},
      dem_seeds_fine{21, 22, 23, 24};
  const int ed_blocks = 16, dem_blocks = 6;  // of 25 t_mf

  std::vector<std::vector<EngineResult>> results;
  for (double phi : fractions) {
    const double l = std::sqrt(n * M_PI / (4 * phi));
    const Box box{l, l, true};
    Plan plan;
    plan.t_mf = mean_free_time(phi);
    SmallScene scene;
    scene.n = n;
    scene.lx = scene.ly = l;
    scene.restitution = 1;
    scene.steps_per_contact = 20;
    std::vector<EngineResult> row;
    plan.blocks = ed_blocks;
    row.push_back(run_engine("ED", 0, ed_seeds, box.area(), plan, [&](std::uint64_t seed) {
      SmallScene s = scene;
      s.seed = seed;
      return EdEngine(EdSettings{box, 1.0}, s.initial(true));
    }));
    plan.blocks = dem_blocks;
    for (double tc : {0.01, 0.005}) {
      row.push_back(run_engine(tc == 0.01 ? "DEM t_c=0.01" : "DEM t_c=0.005", tc,
                               tc == 0.01 ? dem_seeds_coarse : dem_seeds_fine, box.area(), plan,
                               [&](std::uint64_t seed) {
                                 SmallScene s = scene;
                                 s.seed = seed;
                                 s.contact_time = tc;
                                 return s.periodic_box();
                               }));
    }
    std::printf("phi = %.2f: L = %.2f, t_mf = %.4f, done at %.0f s\n", phi, l, plan.t_mf, seconds_since(start));
    results.push_back(row);
  }

  std::printf(
      "\nEquation of state Z = p_xx / (n T), N = %zu, periodic box; ED %zu seeds (%s) x %d t_mf, "
      "DEM %zu seeds (t_c = 0.01: %s; 0.005: %s) x %d t_mf, after 20 t_mf\n",
      n, ed_seeds.size(), seed_list(ed_seeds).c_str(), ed_blocks * 25, dem_seeds_coarse.size(),
      seed_list(dem_seeds_coarse).c_str(), seed_list(dem_seeds_fine).c_str(), dem_blocks * 25);
  std::printf("%5s %-14s %9s %8s %9s %9s %9s %8s | %9s %8s %9s | %9s %9s %8s\n", "phi", "engine", "Z", "err",
              "expected", "Z/exp-1", "tol", "T", "Henderson", "Z/H-1", "Z/Luding-1", "DEM/ED-1", "BH shift", "err");
  std::vector<ValidationRow> table;
  for (std::size_t f = 0; f < fractions.size(); ++f) {
    const double phi = fractions[f];
    const double zh = henderson_z(phi), zl = luding_z(phi);
    const EngineResult& ed = results[f][0];
    {
      const double dev = ed.z.mean / zh - 1, err = ed.z.err / zh, tol = std::max(3 * err, 0.005);
      std::printf("%5.2f %-14s %9.5f %8.5f %9.5f %+9.4f %9.4f %8.4f | %9.5f %+8.4f %+9.4f |\n", phi, ed.name.c_str(),
                  ed.z.mean, ed.z.err, zh, dev, tol, ed.temperature, zh, dev, ed.z.mean / zl - 1);
      INFO("ED, phi = " << phi << ": Z = " << ed.z.mean << " +- " << ed.z.err << ", Henderson " << zh);
      CHECK(std::abs(dev) <= tol);
    }
    std::vector<double> dem_dev, dem_dev_err;
    for (std::size_t k = 1; k < results[f].size(); ++k) {
      const EngineResult& dem = results[f][k];
      const double d = bh_diameter(dem.contact_time, dem.temperature);
      const double expected = henderson_z(phi * d * d);
      const double shift = expected / zh - 1;  // first-order soft-disk shift
      const double allowance = 0.25 * std::abs(shift);
      const double dev = dem.z.mean / expected - 1, err = dem.z.err / expected;
      const double tol = std::max(3 * err, 0.005) + allowance;
      const double vs_ed = dem.z.mean / ed.z.mean - 1;
      const double vs_ed_err = std::hypot(dem.z.err / ed.z.mean, dem.z.mean * ed.z.err / (ed.z.mean * ed.z.mean));
      std::printf("%5.2f %-14s %9.5f %8.5f %9.5f %+9.4f %9.4f %8.4f | %9.5f %+8.4f %+9.4f | %+9.4f %+9.4f %8.4f\n", phi,
                  dem.name.c_str(), dem.z.mean, dem.z.err, expected, dev, tol, dem.temperature, zh, dem.z.mean / zh - 1,
                  dem.z.mean / zl - 1, vs_ed, shift, vs_ed_err);
      INFO(dem.name << ", phi = " << phi << ": Z = " << dem.z.mean << " +- " << dem.z.err << ", ED " << ed.z.mean
                    << ", Henderson at the Barker-Henderson phi d^2 " << expected);
      CHECK(std::abs(dev) <= tol);
      CHECK(std::abs(vs_ed - shift) <= 3 * vs_ed_err + allowance);
      dem_dev.push_back(vs_ed);
      dem_dev_err.push_back(vs_ed_err);
      char quantity[64];
      std::snprintf(quantity, sizeof quantity, "Z at phi %.2f, t_c %g", phi, dem.contact_time);
      table.push_back({quantity, ed.z.mean, ed.z.err, dem.z.mean, dem.z.err, zh});
    }
    std::printf(
        "%5.2f DEM / ED - 1: %+.4f (t_c = 0.01), %+.4f (t_c = 0.005), ratio %.2f (first order: 2), "
        "difference %.4f +- %.4f\n",
        phi, dem_dev[0], dem_dev[1], dem_dev[0] / dem_dev[1], std::abs(dem_dev[0]) - std::abs(dem_dev[1]),
        std::hypot(dem_dev_err[0], dem_dev_err[1]));
    if (f == 2) {  // phi = 0.4
      // First order in t_c: halving t_c halves the deviation. The deviation at t_c = 0.01 is
      // many error bars, so a deviation that did not shrink would miss half of it by ~4
      // error bars (a one-sided "shrinks by 3 sigma" test, with an expected shrink of ~3.5
      // sigma, would fail one run in three).
      INFO("the DEM's deviation from ED must halve with t_c at phi = 0.4: " << dem_dev[0] << " +- " << dem_dev_err[0]
                                                                          << " at 0.01, " << dem_dev[1] << " +- "
                                                                          << dem_dev_err[1] << " at 0.005");
      CHECK(std::abs(dem_dev[0]) > 3 * dem_dev_err[0]);
      CHECK(std::abs(dem_dev[1] - 0.5 * dem_dev[0]) <= 3 * std::hypot(dem_dev_err[1], 0.5 * dem_dev_err[0]));
    }
  }

  report_validation("equation_of_state", table);
  std::printf("\nEquipartition (Tx - Ty) / T, expected 0\n%5s %-14s %10s %9s\n", "phi", "engine", "value", "err");
  for (std::size_t f = 0; f < fractions.size(); ++f)
    for (const EngineResult& r : results[f]) {
      std::printf("%5.2f %-14s %+10.5f %9.5f\n", fractions[f], r.name.c_str(), r.anisotropy.mean, r.anisotropy.err);
      INFO(r.name << ", phi = " << fractions[f] << ": (Tx - Ty) / T = " << r.anisotropy.mean << " +- "
                  << r.anisotropy.err);
      CHECK(std::abs(r.anisotropy.mean) <= 3 * r.anisotropy.err);
    }

  std::printf(
      "\nMaxwell distribution of the velocity components (snapshots 5 t_mf apart, v / sqrt(T) of each run)\n"
      "%5s %-14s %9s %9s %10s %12s %10s %9s\n",
      "phi", "engine", "samples", "KS D", "p (T)", "p (1.1 T)", "kurtosis", "err");
  for (std::size_t f = 0; f < fractions.size(); ++f)
    for (const EngineResult& r : results[f]) {
      std::printf("%5.2f %-14s %9zu %9.5f %10.4f %12.3g %+10.5f %9.5f\n", fractions[f], r.name.c_str(), r.samples,
                  r.ks_d, r.ks_p, r.ks_p_wide, r.kurtosis.mean, r.kurtosis.err);
      INFO(r.name << ", phi = " << fractions[f] << ": KS D = " << r.ks_d << " (p " << r.ks_p << "), excess kurtosis "
                  << r.kurtosis.mean << " +- " << r.kurtosis.err);
      CHECK(r.ks_p > 1e-3);
      CHECK(r.ks_p_wide < 1e-6);
      CHECK(std::abs(r.kurtosis.mean) <= 3 * r.kurtosis.err);
    }
  std::printf("\nequation of state and Maxwell checks: %.0f s\n", seconds_since(start));
}

namespace {

struct HalvesRun {
  double t_lower = 0, t_upper = 0, n_lower = 0, n_upper = 0, drift = 0;
  bool contained = true;
};

// Temperature and density of the lower and upper halves of a walled box, pooled over
// snapshots every t_mf; drift: relative change of T from the first to the last 10
// snapshots.
template <class Engine>
HalvesRun measure_halves(Engine& e, double lx, double ly, double t_mf, double equilibrate, int snapshots) {
  const std::size_t n = e.particles().size();
  e.advance_to(equilibrate * t_mf);
  double count[2] = {0, 0}, s2[2] = {0, 0}, sx[2] = {0, 0}, sy[2] = {0, 0};
  double t_first = 0, t_last = 0;
  HalvesRun r;
  std::vector<double> vx, vy;
  for (int s = 1; s <= snapshots; ++s) {
    e.advance_to((equilibrate + s) * t_mf);
    e.synchronized_velocities(vx, vy);
    const Particles& p = e.particles();
    double k = 0;
    for (std::size_t i = 0; i < n; ++i) {
      const double y = p.y[i];
      r.contained = r.contained && y >= 0.5 - 1e-9 && y <= ly - 0.5 + 1e-9;
      const int h = y < 0.5 * ly ? 0 : 1;
      count[h] += 1;
      s2[h] += vx[i] * vx[i] + vy[i] * vy[i];
      sx[h] += vx[i];
      sy[h] += vy[i];
      k += 0.5 * (vx[i] * vx[i] + vy[i] * vy[i]) / n;
    }
    if (s <= 10) t_first += k / 10;
    if (s > snapshots - 10) t_last += k / 10;
  }
  auto temperature = [&](int h) {
    const double ux = sx[h] / count[h], uy = sy[h] / count[h];
    return 0.5 * s2[h] / count[h] - 0.5 * (ux * ux + uy * uy);
  };
  r.t_lower = temperature(0);
  r.t_upper = temperature(1);
  r.n_lower = count[0] / snapshots / (0.5 * lx * ly);
  r.n_upper = count[1] / snapshots / (0.5 * lx * ly);
  r.drift = t_last / t_first - 1;
  return r;
}

struct HalvesResult {
  MeanErr gradient, lower_density, upper_density, drift;  // (T_l - T_u) / T, n_h / n0 - 1
  double mean_density = 0;
  bool contained = true;
};

template <class MakeEngine>
HalvesResult run_halves(const std::vector<std::uint64_t>& seeds, double lx, double ly, double t_mf, int snapshots,
                        MakeEngine make) {
  std::vector<double> gradient, lower, upper, drift;
  HalvesResult r;
  for (std::uint64_t seed : seeds) {
    auto engine = make(seed);
    const double density = engine.particles().size() / (lx * ly);
    const HalvesRun h = measure_halves(engine, lx, ly, t_mf, 20, snapshots);
    gradient.push_back((h.t_lower - h.t_upper) / (0.5 * (h.t_lower + h.t_upper)));
    lower.push_back(h.n_lower / density - 1);
    upper.push_back(h.n_upper / density - 1);
    drift.push_back(h.drift);
    r.mean_density += 0.5 * (h.n_lower + h.n_upper) / seeds.size();
    r.contained = r.contained && h.contained;
  }
  r.gradient = mean_err(gradient);
  r.lower_density = mean_err(lower);
  r.upper_density = mean_err(upper);
  r.drift = mean_err(drift);
  return r;
}

}  // namespace

TEST_CASE("elastic walls neither heat nor cool: uniform temperature and density between them") {
  const auto start = std::chrono::steady_clock::now();
  const std::size_t n = 2000;
  const double phi = 0.25, ly = 40, lx = n * M_PI / (4 * phi * ly);
  const double t_mf = mean_free_time(phi), n0 = n / (lx * ly);
  const int snapshots = 100;  // one per t_mf
  const std::vector<std::uint64_t> ed_seeds{31, 32, 33, 34, 35, 36, 37, 38}, dem_seeds{41, 42, 43, 44, 45, 46};
  SmallScene scene;
  scene.n = n;
  scene.lx = lx;
  scene.ly = ly;
  scene.restitution = 1;

  auto ed_box = [&](bool heated) {
    return [&, heated](std::uint64_t seed) {
      SmallScene s = scene;
      s.seed = seed;
      EdSettings settings{Box{lx, ly, false}, 1.0};
      settings.bottom_rule = heated ? AnyWallRule{ThermalRule{.temperature = 1.5, .rng = {.seed = seed}}}
                                    : AnyWallRule{SpecularRule{}};
      return EdEngine(settings, s.initial());
    };
  };
  const HalvesResult ed = run_halves(ed_seeds, lx, ly, t_mf, snapshots, ed_box(false));
  const HalvesResult control = run_halves(ed_seeds, lx, ly, t_mf, snapshots, ed_box(true));
  const HalvesResult dem = run_halves(dem_seeds, lx, ly, t_mf, snapshots, [&](std::uint64_t seed) {
    SmallScene s = scene;
    s.seed = seed;
    return s.elastic_box();
  });

  std::printf(
      "\nElastic walls: N = %zu, Lx = %.2f, Ly = %.0f (phi = %.2f), 20 t_mf then %d snapshots 1 t_mf apart "
      "(t_mf = %.3f); ED seeds %s, DEM seeds %s (t_c = 0.01); control: ED with a thermal bottom wall at "
      "T = 1.5, same seeds\n",
      n, lx, ly, phi, snapshots, t_mf, seed_list(ed_seeds).c_str(), seed_list(dem_seeds).c_str());
  std::printf("%-26s %10s %9s %10s %9s %9s | %10s %9s\n", "quantity", "ED", "err", "DEM", "err", "expected", "control",
              "err");
  auto row = [](const char* q, MeanErr a, MeanErr b, double expected, MeanErr c) {
    std::printf("%-26s %+10.5f %9.5f %+10.5f %9.5f %9.5f | %+10.5f %9.5f\n", q, a.mean, a.err, b.mean, b.err, expected,
                c.mean, c.err);
  };
  row("(T_lower - T_upper) / T", ed.gradient, dem.gradient, 0, control.gradient);
  row("n_lower / (N/LxLy) - 1", ed.lower_density, dem.lower_density, 0, control.lower_density);
  row("n_upper / (N/LxLy) - 1", ed.upper_density, dem.upper_density, 0, control.upper_density);
  row("T drift over the window", ed.drift, dem.drift, 0, control.drift);
  std::printf("%-26s %10.6f %9s %10.6f %9s %9.6f | %10.6f\n", "mean density", ed.mean_density, "", dem.mean_density, "",
              n0, control.mean_density);
  std::printf("%-26s %10s %9s %10s %9s %9s | %10s\n", "all disks between walls", ed.contained ? "yes" : "NO", "",
              dem.contained ? "yes" : "NO", "", "yes", control.contained ? "yes" : "NO");

  auto check = [&](const char* name, const HalvesResult& r, double drift_tolerance) {
    INFO(name);
    CHECK(std::abs(r.gradient.mean) <= 3 * r.gradient.err);
    CHECK(std::abs(r.lower_density.mean) <= 3 * r.lower_density.err);
    CHECK(std::abs(r.upper_density.mean) <= 3 * r.upper_density.err);
    CHECK(std::abs(r.mean_density / n0 - 1) < 1e-12);
    CHECK(r.contained);
    CHECK(std::abs(r.drift.mean) < drift_tolerance);
  };
  check("ED", ed, 1e-9);
  check("DEM", dem, 1e-3);
  // The same checks flag a wall that heats.
  CHECK(std::abs(control.gradient.mean) > 3 * control.gradient.err);
  CHECK(std::abs(control.lower_density.mean) > 3 * control.lower_density.err);
  CHECK(std::abs(control.drift.mean) > 1e-3);
  std::printf("elastic-wall checks: %.0f s\n", seconds_since(start));
}
