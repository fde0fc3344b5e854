#pragma once
// Invariants every state of the soft-disk engine must meet, whatever the scene, checked
// from outside the engine: finite state; contact forces that are exactly the law's
// clamped, repulsive pair forces; overlaps; P_x; the energy ledger; disks inside the box
// (as far as the engine promises between list builds); the same trajectory at 1 and 2
// threads. A case drives the engine and calls InvariantWatch::check after the steps it
// wants examined; the figures come back for the case to print and bound.
#include <tbb/global_control.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <vector>

#include "shaker/contact/linear_spring_dashpot.hpp"
#include "shaker/neighbor/neighbor_list.hpp"
#include "shaker/state/box.hpp"
#include "shaker/state/particles.hpp"
#include "shaker/util/digest.hpp"
#include "support/small_scenes.hpp"

namespace shaker::testing {

// One pass over the pairs: the largest overlap, and how far the engine's force on each
// disk is from the sum over its touching partners of f_ij n_ij with
// f_ij = max(0, k overlap + gamma approach), from the current positions and the half-step
// velocities the engine's force pass used (they are what step() leaves behind).
struct PairAudit {
  double max_overlap = 0;
  std::uint64_t contacts = 0;  // touching pairs i < j
  // Touching pairs where spring + dashpot would pull the disks together, so the clamp holds
  // the force at zero: the figure that shows a case reaches the attractive regime at all.
  std::uint64_t clamped = 0;
  // Largest |F_engine - F_law| over disks, relative to the sum of the magnitudes of the
  // pair forces on that disk; absolute (in force units) for disks without contacts.
  double force_mismatch = 0;
};

namespace detail {
template <class Partners>
PairAudit audit(const Particles& p, const Box& box, const LinearSpringDashpot& law, Partners&& partners) {
  PairAudit a;
  for (std::uint32_t i = 0; i < p.size(); ++i) {
    double fx = 0, fy = 0, magnitude = 0;
    partners(i, [&](std::uint32_t j) {
      const auto [dx, dy] = box.separation(p.x[i] - p.x[j], p.y[i] - p.y[j]);
      const double r2 = dx * dx + dy * dy;
      if (!(r2 < 1)) return;
      const double r = std::sqrt(r2);
      const double nx = dx / r, ny = dy / r;
      const double approach = -((p.vx[i] - p.vx[j]) * nx + (p.vy[i] - p.vy[j]) * ny);
      const double raw = law.stiffness * (1 - r) + law.damping * approach;
      const double f = std::max(0.0, raw);
      fx += f * nx;
      fy += f * ny;
      magnitude += f;
      if (i < j) {
        ++a.contacts;
        a.max_overlap = std::max(a.max_overlap, 1 - r);
        if (raw < 0) ++a.clamped;
      }
    });
    const double off = std::hypot(p.fx[i] - fx, p.fy[i] - fy);
    a.force_mismatch = std::max(a.force_mismatch, magnitude > 0 ? off / magnitude : off);
  }
  return a;
}
}  // namespace detail

// Every pair, minimum image: independent of the engine's neighbor list.
inline PairAudit audit_all_pairs(const Particles& p, const Box& box, const LinearSpringDashpot& law) {
  return detail::audit(p, box, law, [&](std::uint32_t i, auto&& visit) {
    for (std::uint32_t j = 0; j < p.size(); ++j)
      if (j != i) visit(j);
  });
}

// The entries of the engine's list (complete for every touching pair: neighbor_list_test).
inline PairAudit audit_listed_pairs(const Particles& p, const Box& box, const LinearSpringDashpot& law,
                                    const NeighborList& list) {
  return detail::audit(p, box, law, [&](std::uint32_t i, auto&& visit) { list.for_each_partner(i, visit); });
}

// Figures over the checked steps of a run.
struct RunFigures {
  bool finite = true;
  double max_overlap = 0;
  double force_mismatch = 0;
  std::uint64_t clamped = 0;       // summed over checked steps
  std::uint64_t touching_steps = 0;  // checked steps with at least one contact
  double px_change = 0;            // largest |P_x - P_x(0)|
  double px_scale = 0;             // sum |v_x| at the start, for a round-off bound
  double ledger_mismatch = 0;      // largest |E - E(0) - (injected - dissipated)|
  double final_ledger_mismatch = 0;
  double initial_energy = 0, energy = 0, injected = 0, dissipated = 0;
  double fastest = 0;  // largest speed (half-step velocity) seen
  double x_stray = 0;  // farthest any x has been outside [0, lx]
  double y_stray = 0;  // farthest any centre has been past a wall's contact plane
  std::uint64_t checks = 0;

  // Round-off of N additions of the velocities, per the conservation test's figure.
  double px_bound() const { return 1e-12 * std::max(1.0, px_scale); }
  // The ledger's second-order bias at t_c / dt = 20: below 1% of the dissipated energy
  // (conservation_test, power_balance_test), plus `spring_walk`, the spring's random
  // per-collision error where the dissipation is too small to hide it.
  double ledger_bound(double spring_walk) const { return 1e-2 * dissipated + spring_walk; }
  void print(const char* what) const {
    std::printf(
        "%s: %llu checks; finite %d; max overlap %.4e; force mismatch %.1e; clamped contact-steps %llu; "
        "|dP_x| %.1e (bound %.1e); energy %.6g -> %.6g, injected %.6g, dissipated %.6g, ledger mismatch %.3e "
        "(final %.3e); fastest %.3f; x stray %.3e, y stray %.3e\n",
        what, (unsigned long long)checks, int(finite), max_overlap, force_mismatch, (unsigned long long)clamped,
        px_change, px_bound(), initial_energy, energy, injected, dissipated, ledger_mismatch, final_ledger_mismatch,
        fastest, x_stray, y_stray);
  }
};

// Watches a DemEngine through a run. Walls (when the box is not periodic in y) are taken
// at y = 0 and y = ly, contact planes at 0.5 and ly - 0.5.
template <class Engine>
class InvariantWatch {
 public:
  // `all_pairs`: audit every pair (O(N^2)) rather than the list entries.
  explicit InvariantWatch(const Engine& e, bool all_pairs = true) : all_pairs_(all_pairs) {
    f_.initial_energy = energy(e);
    f_.energy = f_.initial_energy;
    px0_ = momentum_x(e);
    std::vector<double> vx, vy;
    e.synchronized_velocities(vx, vy);
    for (double v : vx) f_.px_scale += std::abs(v);
    check(e);
  }

  void check(const Engine& e) {
    ++f_.checks;
    const Particles& p = e.particles();
    const Box& box = e.settings().box;
    for (std::size_t i = 0; i < p.size(); ++i)
      for (double v : {p.x[i], p.y[i], p.vx[i], p.vy[i], p.fx[i], p.fy[i]})
        if (!std::isfinite(v)) f_.finite = false;
    if (!f_.finite) return;
    const PairAudit a = all_pairs_ ? audit_all_pairs(p, box, e.law())
                                   : audit_listed_pairs(p, box, e.law(), e.neighbor_list());
    f_.max_overlap = std::max(f_.max_overlap, a.max_overlap);
    f_.force_mismatch = std::max(f_.force_mismatch, a.force_mismatch);
    f_.clamped += a.clamped;
    f_.touching_steps += a.contacts > 0;
    f_.px_change = std::max(f_.px_change, std::abs(momentum_x(e) - px0_));
    const Ledger& l = e.ledger();
    f_.energy = energy(e);
    f_.injected = l.bottom_wall_injected + l.top_wall_injected;
    f_.dissipated = l.pairs.dissipated_energy;
    f_.final_ledger_mismatch = f_.energy - f_.initial_energy - (f_.injected - f_.dissipated);
    f_.ledger_mismatch = std::max(f_.ledger_mismatch, std::abs(f_.final_ledger_mismatch));
    for (std::size_t i = 0; i < p.size(); ++i) {
      f_.fastest = std::max(f_.fastest, std::hypot(p.vx[i], p.vy[i]));
      f_.x_stray = std::max({f_.x_stray, -p.x[i], p.x[i] - box.lx});
      if (!box.periodic_y) f_.y_stray = std::max({f_.y_stray, 0.5 - p.y[i], p.y[i] - (box.ly - 0.5)});
    }
  }

  const RunFigures& figures() const { return f_; }

  static double energy(const Engine& e) { return kinetic_energy(e) + e.potential_energy(); }

 private:
  bool all_pairs_;
  double px0_ = 0;
  RunFigures f_;
};

// Steps `engine` `steps` times, checking after every `every`-th step and after the last.
template <class Engine>
RunFigures watched_run(Engine& engine, std::uint64_t steps, std::uint64_t every = 1, bool all_pairs = true) {
  InvariantWatch<Engine> w(engine, all_pairs);
  for (std::uint64_t k = 1; k <= steps; ++k) {
    engine.step();
    if (k % every == 0 || k == steps) w.check(engine);
  }
  return w.figures();
}

// Digests after `steps` steps of the engine `make()` builds, at 1 and at 2 threads. Below
// the engine's serial thresholds (8192 disks for the drift, 2048 disks with neighbors for
// the forces) both runs take the serial path, and the pair checks the contract there;
// above them the blocks run on two threads.
template <class Make>
std::pair<std::uint64_t, std::uint64_t> digests_at_1_and_2_threads(const Make& make, std::uint64_t steps) {
  std::uint64_t d[2];
  for (int threads : {1, 2}) {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
    auto e = make();
    e.run(steps);
    d[threads - 1] = state_digest(e.particles(), e.settings().box, e.steps());
  }
  return {d[0], d[1]};
}

}  // namespace shaker::testing
