#include "state_point.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numeric>
#include <span>
#include <stdexcept>

#include "shaker/analysis/mean_error.hpp"
#include "shaker/dem/dem_engine.hpp"
#include "shaker/ed/ed_engine.hpp"
#include "shaker/init/initial_state.hpp"
#include "common/dem_box.hpp"
#include "shaker/walls/wall_rule_registry.hpp"

namespace shaker::eos {

namespace {

// What one block of the measurement gathered.
struct Block {
  double temperature = 0, pxx = 0;
  std::vector<double> rho_x;
};

double correlation(const std::vector<double>& a, const std::vector<double>& b) {
  const double ma = std::accumulate(a.begin(), a.end(), 0.0) / a.size();
  const double mb = std::accumulate(b.begin(), b.end(), 0.0) / b.size();
  double ab = 0, aa = 0, bb = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    ab += (a[i] - ma) * (b[i] - mb);
    aa += (a[i] - ma) * (a[i] - ma);
    bb += (b[i] - mb) * (b[i] - mb);
  }
  return aa > 0 && bb > 0 ? ab / std::sqrt(aa * bb) : 0.0;
}

// Collisions made elastic by the TC model (event-driven), none for soft disks.
template <class Engine>
std::uint64_t made_elastic(const Engine& e) {
  if constexpr (requires { e.collisions_made_elastic(); })
    return e.collisions_made_elastic();
  else
    return 0;
}

template <class Engine>
PointResult measure(Engine& e, const SceneOptions& o, const PointPlan& plan, const std::function<bool()>& abandon) {
  const auto begin = std::chrono::steady_clock::now();
  const Box box = o.box();
  const std::size_t n = e.particles().size();
  PointResult r;
  r.n0 = o.density(), r.q = o.q, r.seed = o.seed, r.disks = n;
  const auto collisions_since = [&](const Ledger& start) {
    return 2.0 * double(e.ledger().pairs.contacts_begun - start.pairs.contacts_begun) / n;
  };
  // A gas that does not collide at all (a handful of disks) would never reach its count:
  // the time is capped at this many time units per collision asked for.
  const double time_cap = 1e3;

  const Ledger origin = e.ledger();
  const std::uint64_t origin_elastic = made_elastic(e);
  const auto share_elastic = [&] {
    const double collisions = double(e.ledger().pairs.contacts_begun - origin.pairs.contacts_begun);
    return collisions > 0 ? double(made_elastic(e) - origin_elastic) / collisions : 0.0;
  };
  // A collapsing gas (ever more collisions per unit time, most of them made elastic) would
  // take forever to reach its count of blocks.
  const auto collapsing = [&] {
    return e.ledger().pairs.contacts_begun - origin.pairs.contacts_begun > 1000 &&
           share_elastic() > max_share_made_elastic;
  };
  double t = e.time();
  while (collisions_since(origin) < plan.transient_collisions &&
         t < time_cap * std::max(1.0, plan.transient_collisions) && !collapsing()) {
    if (abandon()) throw PointAbandoned();
    t += 10 * plan.sample_every;
    e.advance_to(t);
  }

  const std::size_t x_bins = std::max<std::size_t>(2, std::size_t(std::llround(box.lx / plan.x_bin)));
  const std::size_t y_bins = std::max<std::size_t>(1, std::size_t(std::ceil(box.ly)));
  std::vector<double> y_count(y_bins, 0.0), y_energy(y_bins, 0.0);
  std::vector<Block> blocks;
  std::vector<double> vx, vy;
  double samples = 0, sum_tx = 0, sum_ty = 0;
  const Ledger start = e.ledger();
  // At least four blocks: each half of the stationarity check then has an error.
  bool collapsed = false;
  std::vector<double> block_pxx;
  const double cap = plan.pxx_error > 0 ? plan.collision_cap() : plan.measured_collisions;
  const auto precise = [&] {
    if (!(plan.pxx_error > 0)) return true;
    const analysis::MeanError m = analysis::mean_error(block_pxx);
    return m.error <= plan.pxx_error * std::abs(m.mean);
  };
  const auto more = [&] {
    const double done = collisions_since(start);
    return done < plan.measured_collisions || blocks.size() < 4 || (done < cap && !precise());
  };
  while (more() && e.time() - start.time < time_cap * std::max(1.0, cap) && blocks.size() < 100000 && !collapsed) {
    const Ledger block_start = e.ledger();
    Block b;
    b.rho_x.assign(x_bins, 0.0);
    double kinetic = 0, block_samples = 0;
    for (double s = plan.sample_every; s <= plan.block * (1 + 1e-12) && !collapsed; s += plan.sample_every) {
      if (abandon()) throw PointAbandoned();
      e.advance_to(block_start.time + s);
      collapsed = collapsing();
      e.synchronized_velocities(vx, vy);
      const Particles& p = e.particles();
      double mx = 0, my = 0;
      for (std::size_t i = 0; i < n; ++i) mx += vx[i] / n, my += vy[i] / n;
      double sx = 0, sy = 0;
      for (std::size_t i = 0; i < n; ++i) {
        const double ux = vx[i] - mx, uy = vy[i] - my;
        sx += ux * ux, sy += uy * uy;
        const double x = box.wrap_x(p.x[i]);
        b.rho_x[std::min(x_bins - 1, std::size_t(x / box.lx * x_bins))] += 1;
        const std::size_t k = std::min(y_bins - 1, std::size_t(std::max(0.0, p.y[i])));
        y_count[k] += 1;
        y_energy[k] += 0.5 * (ux * ux + uy * uy);
      }
      sum_tx += sx / n, sum_ty += sy / n, samples += 1;
      b.temperature += 0.5 * (sx + sy) / n;
      kinetic += sx / box.area();
      block_samples += 1;
    }
    const double elapsed = e.time() - block_start.time;
    b.temperature /= block_samples;
    b.pxx = kinetic / block_samples +
            (e.ledger().pairs.virial_xx_time_integral - block_start.pairs.virial_xx_time_integral) /
                (elapsed * box.area());
    block_pxx.push_back(b.pxx);
    blocks.push_back(std::move(b));
  }
  r.pxx_error_reached = precise();
  const Ledger& end = e.ledger();
  r.measured_time = end.time - start.time;
  r.collisions_per_disk = collisions_since(start);
  r.collision_rate = r.collisions_per_disk / r.measured_time;
  r.blocks = static_cast<int>(blocks.size());
  r.share_made_elastic = share_elastic();
  r.collapsed = collapsed;

  std::vector<double> temperatures;
  for (const Block& b : blocks) temperatures.push_back(b.temperature);
  const analysis::MeanError t_all = analysis::mean_error(temperatures), p_all = analysis::mean_error(block_pxx);
  r.temperature = t_all.mean, r.temperature_block_error = t_all.error;
  r.pxx = p_all.mean, r.pxx_block_error = p_all.error;
  r.temperature_x = sum_tx / samples, r.temperature_y = sum_ty / samples;
  r.pxx_collisional = (end.pairs.virial_xx_time_integral - start.pairs.virial_xx_time_integral) /
                      (r.measured_time * box.area());
  r.pxx_kinetic = r.pxx - r.pxx_collisional;
  r.pyy_top = (end.top_wall_impulse - start.top_wall_impulse) / (r.measured_time * box.lx);

  const std::size_t half = blocks.size() / 2;
  const analysis::MeanError first = analysis::mean_error(std::span(temperatures).first(half));
  const analysis::MeanError second = analysis::mean_error(std::span(temperatures).subspan(half));
  r.drift = (second.mean - first.mean) / r.temperature;
  r.drift_error = std::hypot(first.error, second.error) / r.temperature;
  // Stationary: the halves agree within 3 of their errors (or within 1%, when the errors
  // are too small to tell).
  r.stationary = std::abs(r.drift) <= std::max(3 * r.drift_error, 0.01);

  double correlations = 0;
  for (std::size_t k = 1; k < blocks.size(); ++k) correlations += correlation(blocks[k - 1].rho_x, blocks[k].rho_x);
  r.profile_correlation = blocks.size() > 1 ? correlations / (blocks.size() - 1) : 0.0;
  r.homogeneous = r.profile_correlation < inhomogeneity_threshold;

  r.density_profile.resize(y_bins);
  r.temperature_profile.resize(y_bins);
  for (std::size_t k = 0; k < y_bins; ++k) {
    r.density_profile[k] = y_count[k] / (samples * box.lx * box.ly / y_bins);
    r.temperature_profile[k] = y_count[k] > 0 ? y_energy[k] / y_count[k] : 0.0;
  }
  r.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - begin).count();
  return r;
}

}  // namespace

PointResult run_state_point(const SceneOptions& o, const PointPlan& plan, const std::function<bool()>& abandon) {
  const Particles initial = initial_state({o.particle_count(), o.initial_temperature, o.seed}, o.box());
  if (o.engine == "ed") {
    EdEngine e(EdSettings{.box = o.box(),
                          .restitution = o.contact().restitution,
                          .tc_time = o.tc_model_time,
                          .bottom_rule = make_wall_rule(o.bottom_wall, o.bottom_wall_parameters())},
               initial);
    return measure(e, o, plan, abandon);
  }
  return with_dem_box(o, [&](const auto& box) {
    auto e = box.template engine<PairNeeds{.contacts = true, .virial = true}>(initial);
    return measure(e, o, plan, abandon);
  });
}

}  // namespace shaker::eos
