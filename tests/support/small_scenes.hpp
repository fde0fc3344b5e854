#pragma once
// Small engines for tests: the paper's walls or fully elastic ones, all observables' pair
// tallies on, built from a handful of numbers.
#include <tbb/global_control.h>

#include "shaker/contact/restitution_calibration.hpp"
#include "shaker/init/initial_state.hpp"
#include "shaker/dem/dem_engine.hpp"
#include "shaker/walls/wall_rules.hpp"

namespace shaker::testing {

inline constexpr PairNeeds all_tallies{true, true, true};

using ThermalBox = DemEngine<Wall<ThermalRule>, Wall<SpecularRule>, NoBodyForce, all_tallies>;
using ElasticBox = DemEngine<Wall<SpecularRule>, Wall<SpecularRule>, NoBodyForce, all_tallies>;
using PeriodicBox = DemEngine<NoWall, NoWall, NoBodyForce, all_tallies>;

struct SmallScene {
  std::size_t n = 300;
  double lx = 20, ly = 100;
  double restitution = 0.96;
  double contact_time = 0.01;
  double steps_per_contact = 20;
  double skin = 0.3;
  NeighborMethod neighbor = NeighborMethod::cell_list;
  std::uint64_t seed = 7;
  double wall_temperature = 1;
  double initial_temperature = 1;
  // false: the textbook coefficients, uncalibrated (at restitution 1 a purely conservative
  // spring, whose integrator the energy tests examine).
  bool calibrated = true;

  DemSettings settings(bool periodic_y = false) const {
    const ContactSpec c{restitution, contact_time, steps_per_contact};
    const LinearSpringDashpot law = calibrated ? calibrated_law(c) : continuous_time_law(restitution, contact_time);
    return {Box{lx, ly, periodic_y}, law, c.time_step(), skin, neighbor, 10};
  }
  Particles initial(bool periodic_y = false) const {
    return initial_state({n, initial_temperature, seed}, Box{lx, ly, periodic_y});
  }
  ThermalBox thermal_box() const {
    return ThermalBox(settings(), initial(), {{0.0, 1.0}, {wall_temperature, {seed}}}, {{ly, -1.0}, {}});
  }
  ElasticBox elastic_box() const { return ElasticBox(settings(), initial(), {{0.0, 1.0}, {}}, {{ly, -1.0}, {}}); }
  PeriodicBox periodic_box() const { return PeriodicBox(settings(true), initial(true)); }
};

// Total kinetic energy at the current time (synchronized velocities).
template <class Engine>
double kinetic_energy(const Engine& e) {
  std::vector<double> vx, vy;
  e.synchronized_velocities(vx, vy);
  double k = 0;
  for (std::size_t i = 0; i < vx.size(); ++i) k += 0.5 * (vx[i] * vx[i] + vy[i] * vy[i]);
  return k;
}

template <class Engine>
double momentum_x(const Engine& e) {
  std::vector<double> vx, vy;
  e.synchronized_velocities(vx, vy);
  double p = 0;
  for (double v : vx) p += v;
  return p;
}

}  // namespace shaker::testing
