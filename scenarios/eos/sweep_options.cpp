#include "sweep_options.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <utility>

#include "shaker/contact/linear_spring_dashpot.hpp"

namespace shaker::eos {

// The presets. "fast": Ly = 50 (the control parameter goes as q (n0 Ly)^2, so q four times
// the paper's sits about as far from the critical point), monotonic and looping q on
// either side of it, the event-driven engine. "paper": the paper's Ly = 100 and q = 0.0032 (monotonic), 0.0070
// (loop) and values between and around them to place the critical point.
void apply_preset(const std::string& name, SweepOptions& s, SceneOptions& o, PointPlan& plan) {
  if (name == "paper") {
    o.ly = 100, o.lx = 20;
    s.q = {0.0032, 0.0045, 0.0055, 0.0062, 0.0070, 0.0085};
    s.n0.clear();
    for (double n = 0.05; n <= 0.3501; n += 0.025) s.n0.push_back(n);
    s.seeds = 6;
    plan.transient_collisions = 500, plan.measured_collisions = 20000, plan.block = 2000, plan.pxx_error = 0;
  } else if (name == "fast") {
    o.ly = 50, o.lx = 20, o.engine = "ed";
    s.q = {0.006, 0.009, 0.0128, 0.018, 0.023, 0.028};
    s.n0.clear();
    for (int k = 1; k <= 16; ++k) s.n0.push_back(0.025 * k);
    s.seeds = 3;
    plan.transient_collisions = 200, plan.measured_collisions = 4000, plan.block = 500, plan.pxx_error = 0;
  } else {
    throw std::invalid_argument("--preset " + name + " is not a preset (fast, paper)");
  }
}

std::string describe(const SweepOptions& s, const SceneOptions& o, const PointPlan& plan) {
  std::ostringstream d;
  d.precision(17);
  d << "engine=" << o.engine << " lx=" << o.lx << " ly=" << o.ly << " tc=" << o.tc << " spc=" << o.steps_per_contact
    << " tc_model=" << o.tc_model_time << " wall=" << o.bottom_wall << " T_wall=" << o.wall_temperature
    << " transient=" << plan.transient_collisions << " collisions=" << plan.measured_collisions
    << " block=" << plan.block << " sample=" << plan.sample_every << " seeds=" << s.first_seed << "+" << s.seeds
    << (o.contact_law == LinearSpringDashpot::name ? "" : " contact=" + o.contact_law);  // older sweeps name none: linear
  if (plan.pxx_error > 0) d << " pxx_error=" << plan.pxx_error << " cap=" << plan.collision_cap();  // older: none
  d << " q=";
  for (double v : s.q) d << v << ",";
  d << " n0=";
  for (double v : s.n0) d << v << ",";
  return d.str();
}

void check_analysis(const analysis::LoopSettings& loop) {
  if (loop.degree < 1 || loop.degree > 20)
    throw std::invalid_argument("--degree " + std::to_string(loop.degree) + " must be from 1 to 20");
  if (!(std::isfinite(loop.significance) && loop.significance > 0))
    throw std::invalid_argument("--significance " + format_number(loop.significance) +
                                " must be a positive number of standard errors");
  if (!(loop.fit_n0_min >= 0 && loop.fit_n0_min < loop.fit_n0_max && !std::isnan(loop.fit_n0_max)))
    throw std::invalid_argument("--fit-range " + format_number(loop.fit_n0_min) + " " +
                                format_number(loop.fit_n0_max) +
                                " must be two densities, the first at least 0 and below the second");
}

namespace {

// A list flag's values, distinct: two points the same (or the same as printed, %g) would
// count one state's runs as independent seeds and understate every error.
void check_distinct(const std::vector<double>& values, const char* flag) {
  for (std::size_t i = 0; i < values.size(); ++i)
    for (std::size_t j = i + 1; j < values.size(); ++j)
      if (format_number(values[i]) == format_number(values[j]))
        throw std::invalid_argument(std::string(flag) + " " + format_number(values[i]) + " is given twice" +
                                    (values[i] == values[j] ? "" : " (as printed)") +
                                    ": its points would be counted as independent; give each value once");
}

}  // namespace

void check_sweep(const SweepOptions& s, const PointPlan& plan) {
  check_distinct(s.q, "--q");
  check_distinct(s.n0, "--n0");
  if (s.seeds < 2) throw std::invalid_argument("--seeds " + std::to_string(s.seeds) + ": errors need at least 2");
  // The points' columns are float64, in which every whole number up to 2^53 is exact.
  constexpr std::uint64_t exact = std::uint64_t(1) << 53;
  if (s.first_seed > exact - std::uint64_t(s.seeds) + 1)
    throw std::invalid_argument("--first-seed " + std::to_string(s.first_seed) + " with --seeds " +
                                std::to_string(s.seeds) + " passes 2^53 = 9007199254740992, beyond which a sweep's "
                                "file cannot hold a seed exactly");
  const double points = double(s.q.size()) * double(s.n0.size()) * double(s.seeds);
  if (points > 1e6)
    throw std::invalid_argument("--seeds " + std::to_string(s.seeds) + " makes " + format_number(points) +
                                " points over the --q and --n0 lists: at most 1e6");
  if (s.jobs < 0) throw std::invalid_argument("--jobs " + std::to_string(s.jobs) + " must not be negative");
  for (const auto& [v, name] : {std::pair{plan.measured_collisions, "--collisions"}, {plan.block, "--block"}})
    if (!std::isfinite(v) || v <= 0)
      throw std::invalid_argument(std::string(name) + " " + format_number(v) + " must be finite and positive");
  if (!std::isfinite(plan.pxx_error) || plan.pxx_error < 0 || plan.pxx_error >= 1)
    throw std::invalid_argument("--pxx-error " + format_number(plan.pxx_error) +
                                " must be a share of p_xx in [0, 1) (0: measure --collisions only)");
  if (!std::isfinite(plan.max_collisions) || plan.max_collisions < 0 || plan.max_collisions > 1e12)
    throw std::invalid_argument("--max-collisions " + format_number(plan.max_collisions) +
                                " must be in [0, 1e12] (0: 20 x --collisions)");
  if (plan.pxx_error > 0 && plan.max_collisions > 0 && plan.max_collisions < plan.measured_collisions)
    throw std::invalid_argument("--max-collisions " + format_number(plan.max_collisions) + " is below --collisions " +
                                format_number(plan.measured_collisions) + ", the least a point measures");
  if (!std::isfinite(plan.transient_collisions) || plan.transient_collisions < 0)
    throw std::invalid_argument("--transient " + format_number(plan.transient_collisions) +
                                " must be finite and not negative");
  if (plan.block < plan.sample_every)
    throw std::invalid_argument("--block " + format_number(plan.block) + " is shorter than the sampling interval " +
                                format_number(plan.sample_every) + ": a block would hold no sample");
  // A point measures at least 4 blocks, within its time cap (state_point.cpp).
  const double longest = 1e3 * std::max(1.0, plan.measured_collisions) / 4;
  if (plan.block > longest)
    throw std::invalid_argument("--block " + format_number(plan.block) + " is longer than a point's measurement " +
                                "runs (4 blocks within 1000 time units per collision asked: at most " +
                                format_number(longest) + ")");
}

}  // namespace shaker::eos
