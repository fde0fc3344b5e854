#pragma once
// Scenes and bounds shared by the hard cases (hard_cases_test, hard_cases_long_test): small
// engines built from explicit disks, the figures each invariant is held to, and the check
// of all of them at once.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <utility>

#include "shaker/contact/restitution_calibration.hpp"
#include "support/dem_invariants.hpp"
#include "support/small_scenes.hpp"

namespace shaker::testing::hard {

// The scenarios' defaults: t_c = 0.02, 20 steps per contact, q = 0.02.
inline constexpr double default_tc = 0.02;
inline constexpr double default_steps = 20;
inline constexpr double default_restitution = 0.96;
inline constexpr double skin = 0.3;
inline const ContactSpec default_spec{default_restitution, default_tc, default_steps};

// Scenes are built disk by disk from scalars. (Not from brace lists of constants: GCC 12.2
// at -O2 with AVX-512, as -march=native gives on such machines, stores the initializer
// list {20, 20, 0, 0} of doubles as {20, 20, 20, 20}.)
struct Scene {
  Particles p;
  Scene& disk(double x, double y, double vx, double vy) {
    p.x.push_back(x);
    p.y.push_back(y);
    p.vx.push_back(vx);
    p.vy.push_back(vy);
    p.fx.push_back(0);
    p.fy.push_back(0);
    p.id.push_back(static_cast<std::uint32_t>(p.id.size()));
    return *this;
  }
};

inline DemSettings settings_for(const Box& box, const ContactSpec& spec) {
  return {.box = box, .dt = spec.time_step(), .skin = skin, .neighbor_method = NeighborMethod::cell_list,
          .reorder_every = 10};
}
// `calibrated` false: the textbook law, at restitution 1 a purely conservative spring.
inline LinearSpringDashpot law_for(const ContactSpec& spec, bool calibrated = true) {
  return calibrated ? calibrated_law(spec) : continuous_time_law(spec.restitution, spec.contact_time);
}

inline PeriodicBox periodic_engine(const Box& box, const ContactSpec& spec, Particles p,
                                   bool calibrated = true) {
  return PeriodicBox(settings_for(box, spec), law_for(spec, calibrated), std::move(p));
}
inline ThermalBox thermal_engine(const Box& box, const ContactSpec& spec, Particles p,
                                 std::uint64_t seed = 7) {
  return ThermalBox(settings_for(box, spec), law_for(spec), std::move(p), thermal_bottom(1.0, seed),
                    elastic_top(box.ly));
}
inline ElasticBox elastic_engine(const Box& box, const ContactSpec& spec, Particles p,
                                 bool calibrated = true) {
  return ElasticBox(settings_for(box, spec), law_for(spec, calibrated), std::move(p), elastic_bottom(),
                    elastic_top(box.ly));
}

// Velocity Verlet's oscillation overshoots the continuous amplitude v / omega by
// (omega dt)^2 / 8 to leading order (its conserved discrete energy carries the factor
// 1 - (omega dt)^2 / 4), and the kink at first touch moves the energy by up to the phase
// spread (5e-4 at 20 steps per contact). The bounds allow twice the first.
inline double overshoot(const ContactSpec& spec) { return 1 + std::pow(M_PI / spec.steps_per_contact, 2) / 4; }

// Largest overlap of a binary collision at relative normal speed w: the oscillator of
// reduced mass 1/2 reaches w / omega = w t_c / pi; damping only lowers it.
inline double binary_overlap_bound(double w, const ContactSpec& spec) {
  return w * spec.contact_time / M_PI * overshoot(spec);
}

// A gas's bound: two of the fastest disks seen, head-on.
inline double gas_overlap_bound(const RunFigures& f, const ContactSpec& spec) {
  return binary_overlap_bound(2 * f.fastest, spec);
}

// Largest overlap any pair can reach while the total energy E stays in the springs'
// reach: all of it in one spring, k d^2 / 2 = E. Holds for any number of disks while no
// wall injects energy (the scheme's own gain is the kink error, far inside `overshoot`).
inline double energy_overlap_bound(double energy, const ContactSpec& spec, const LinearSpringDashpot& law) {
  return std::sqrt(2 * energy / law.stiffness) * overshoot(spec);
}

// e^2 - 1 of the undamped scheme spans this over the contact phases: the size of the
// spring's energy error in one collision, as a fraction of its normal relative energy.
inline double kink_error(const ContactSpec& spec) {
  const PhaseStatistics s = phase_averaged_restitution(continuous_time_law(1, spec.contact_time), spec.time_step());
  return s.max * s.max - s.min * s.min;
}

// The ledger's bound for a gas at 20 steps per contact: 1% of the dissipated energy
// (power_balance_test and conservation_test), plus the random walk of the spring's
// per-collision error, which a weak dissipation does not hide: `contacts` collisions of
// normal energy ~T (a Maxwellian gas's collision average), each off by a random share with
// the sd of e^2 (2 sd(e)) and a spread of energies (sd sqrt(2) T); three sigma.
inline double gas_ledger_bound(const RunFigures& f, const ContactSpec& spec, std::uint64_t contacts,
                               double temperature) {
  const double sd_e = std::sqrt(calibrate(spec).restitution.variance());
  return 1e-2 * f.dissipated + 3 * std::sqrt(double(contacts)) * 2 * sd_e * std::sqrt(2.0) * temperature;
}

// The invariants every case shares.
inline void check_invariants(const RunFigures& f, double overlap_bound, double ledger_bound) {
  INFO("max overlap " << f.max_overlap << " bound " << overlap_bound << "; final ledger mismatch "
                      << f.final_ledger_mismatch << " bound " << ledger_bound);
  CHECK(f.finite);
  CHECK(f.max_overlap < std::min(overlap_bound, 0.5));
  // The forces are the clamped law's to round-off: never attractive, nothing else added.
  CHECK(f.force_mismatch < 1e-12);
  CHECK(f.px_change <= f.px_bound());
  // At the end of the run, as in conservation_test. Mid-contact the synchronized kinetic
  // energy is v(t - dt/2) + dt/2 F, an O(dt) estimate under a strong dashpot, so the
  // largest mismatch during a run is printed but not bounded.
  CHECK(std::abs(f.final_ledger_mismatch) <= ledger_bound);
  // Between list builds a disk moves at most skin / 2 from where the build wrapped it.
  CHECK(f.x_stray <= 0.5 * skin);
  // The walls put every disk they reach back on their side of the contact plane.
  CHECK(f.y_stray <= 1e-12);
}

template <class Make>
inline void check_digests(const char* what, const Make& make, std::uint64_t steps) {
  const auto [one, two] = digests_at_1_and_2_threads(make, steps);
  std::printf("%s: digest after %llu steps at 1 thread %s, at 2 threads %s\n", what, (unsigned long long)steps,
              hex_digest(one).c_str(), hex_digest(two).c_str());
  CHECK(one == two);
}

// Angular momentum about the origin, from the half-step velocities. Kicks by central pair
// forces (the dashpot's too: it acts along the line of centres) exert no torque, and a
// drift r += dt v keeps r x v, so velocity Verlet conserves it to round-off while no wall
// acts and no disk is wrapped.
inline double angular_momentum(const Particles& p) {
  double l = 0;
  for (std::size_t i = 0; i < p.size(); ++i) l += p.x[i] * p.vy[i] - p.y[i] * p.vx[i];
  return l;
}

inline double speed_of(const Particles& p, std::size_t i) { return std::hypot(p.vx[i], p.vy[i]); }

// Index of the disk with identity `id` (reordering moves disks in memory).
inline std::size_t index_of(const Particles& p, std::uint32_t id) {
  return static_cast<std::size_t>(std::find(p.id.begin(), p.id.end(), id) - p.id.begin());
}

}  // namespace shaker::testing::hard
