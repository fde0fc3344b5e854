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

using ThermalBox = DemEngine<LinearSpringDashpot, Wall<ThermalRule>, Wall<SpecularRule>, NoBodyForce, all_tallies>;
using ElasticBox = DemEngine<LinearSpringDashpot, Wall<SpecularRule>, Wall<SpecularRule>, NoBodyForce, all_tallies>;
using PeriodicBox = DemEngine<LinearSpringDashpot, NoWall, NoWall, NoBodyForce, all_tallies>;
template <class Law>
using PeriodicBoxOf = DemEngine<Law, NoWall, NoWall, NoBodyForce, all_tallies>;
template <class Law>
using ThermalBoxOf = DemEngine<Law, Wall<ThermalRule>, Wall<SpecularRule>, NoBodyForce, all_tallies>;

// The walls of a box of height ly.
inline Wall<SpecularRule> elastic_bottom() { return {.plane = {.position = 0, .normal = 1}, .rule = {}}; }
inline Wall<SpecularRule> elastic_top(double ly) { return {.plane = {.position = ly, .normal = -1}, .rule = {}}; }
inline Wall<ThermalRule> thermal_bottom(double temperature, std::uint64_t seed) {
  return {.plane = {.position = 0, .normal = 1}, .rule = {.temperature = temperature, .rng = {.seed = seed}}};
}

struct SmallScene {
  std::size_t n = 300;
  double lx = 20, ly = 100;
  double restitution = 0.96;
  double contact_time = 0.01;
  double steps_per_contact = 20;
  double skin = 0.3;
  bool adapt_skin = false;
  NeighborMethod neighbor = NeighborMethod::cell_list;
  std::uint64_t seed = 7;
  double wall_temperature = 1;
  double initial_temperature = 1;
  // false: the textbook coefficients, uncalibrated (at restitution 1 a purely conservative
  // spring, whose integrator the energy tests examine).
  bool calibrated = true;
  double matched_up_to_speed = 0;  // hard-disk matching up to this approach speed (matched_law())

  ContactSpec contact() const { return {restitution, contact_time, steps_per_contact, matched_up_to_speed}; }
  bool matched() const { return matched_up_to_speed > 0; }
  DemSettings settings(bool periodic_y = false) const {
    return {.box = {lx, ly, periodic_y},
            .dt = contact().time_step(),
            .skin = skin,
            .adapt_skin = adapt_skin,
            .contact_reach = matched() ? matched_law().largest_reach() : 0,
            .neighbor_method = neighbor,
            .reorder_every = 10};
  }
  LinearSpringDashpot law() const {
    return calibrated ? calibrated_law(contact()) : continuous_time_law(restitution, contact_time);
  }
  MatchedSpringDashpot matched_law() const { return MatchedSpringDashpot::calibrate(contact()).law; }
  // f(law) with the scene's law: the matched one where it asks for matching.
  template <class F>
  decltype(auto) with_law(F&& f) const {
    return matched() ? f(matched_law()) : f(law());
  }
  Particles initial(bool periodic_y = false) const {
    return initial_state({n, initial_temperature, seed}, Box{lx, ly, periodic_y});
  }
  ThermalBox thermal_box() const {
    return ThermalBox(settings(), law(), initial(), thermal_bottom(wall_temperature, seed), elastic_top(ly));
  }
  template <class Law>
  ThermalBoxOf<Law> thermal_box_of(const Law& law) const {
    return ThermalBoxOf<Law>(settings(), law, initial(), thermal_bottom(wall_temperature, seed), elastic_top(ly));
  }
  ElasticBox elastic_box() const { return ElasticBox(settings(), law(), initial(), elastic_bottom(), elastic_top(ly)); }
  PeriodicBox periodic_box() const { return PeriodicBox(settings(true), law(), initial(true)); }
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
