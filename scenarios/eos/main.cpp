// shaker-eos: the equation of state p_xx(n0) of the paper's tall narrow box over lists of
// densities, dissipations and seeds, and its van der Waals analysis: per q, whether
// p_xx(n0) has a loop, its spinodals, Maxwell point and coexisting densities with
// bootstrap errors over the seeds; over q, the critical point.
#include <CLI/CLI.hpp>
#include <tbb/info.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <sstream>

#include "common/run_scene.hpp"
#include "common/scene_options.hpp"
#include "shaker/analysis/equation_of_state.hpp"
#include "shaker/io/checkpoint.hpp"
#include "shaker/io/run_files.hpp"
#include "sweep.hpp"

using namespace shaker;
using namespace shaker::eos;

namespace {

struct SweepOptions {
  std::vector<double> n0, q;
  int seeds = 4;
  std::uint64_t first_seed = 1;
  int jobs = 0;  // 0: all cores
  std::string preset;
  analysis::LoopSettings loop;
};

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
    plan.transient_collisions = 500, plan.measured_collisions = 20000, plan.block = 2000;
  } else if (name == "fast") {
    o.ly = 50, o.lx = 20, o.engine = "ed";
    s.q = {0.006, 0.009, 0.0128, 0.018, 0.023, 0.028};
    s.n0.clear();
    for (int k = 1; k <= 16; ++k) s.n0.push_back(0.025 * k);
    s.seeds = 3;
    plan.transient_collisions = 200, plan.measured_collisions = 4000, plan.block = 500;
  } else {
    throw std::invalid_argument("--preset " + name + " is not a preset (fast, paper)");
  }
}

// What identifies a sweep: a resumed one must be the same.
std::string describe(const SweepOptions& s, const SceneOptions& o, const PointPlan& plan) {
  std::ostringstream d;
  d.precision(17);
  d << "engine=" << o.engine << " lx=" << o.lx << " ly=" << o.ly << " tc=" << o.tc << " spc=" << o.steps_per_contact
    << " tc_model=" << o.tc_model_time << " wall=" << o.bottom_wall << " T_wall=" << o.wall_temperature
    << " transient=" << plan.transient_collisions << " collisions=" << plan.measured_collisions
    << " block=" << plan.block << " sample=" << plan.sample_every << " seeds=" << s.first_seed << "+" << s.seeds
    << " q=";
  for (double v : s.q) d << v << ",";
  d << " n0=";
  for (double v : s.n0) d << v << ",";
  return d.str();
}

// A sweep's checkpoint: its state is the rows of the finished points (output_rows), so
// the groups a checkpoint holds only say so.
void save_sweep_state(hid_t file) {
  h5::Handle engine = h5::group(file, "/engine");
  h5::set_attribute(engine.get(), "holds", std::string("nothing: the finished points are the output's rows"));
  h5::Handle observers = h5::group(file, "/observers");
}

std::string with_error(const analysis::Estimate& e) {
  char text[96];
  std::snprintf(text, sizeof text, "%.5g +- %.2g", e.value, e.error);
  return text;
}

// Per q: the loop analysis, printed and stored under /analysis.
void analyse(const std::vector<PointResult>& results, const SweepOptions& s, RunOutput& out, Summary& summary) {
  std::map<double, std::map<double, std::vector<double>>> by_q;  // q -> n0 -> p_xx per seed
  std::size_t flagged = 0;
  for (const PointResult& r : results) {
    by_q[r.q][r.n0].push_back(r.pxx);
    if (!r.stationary || !r.homogeneous) ++flagged;
  }
  summary.add("points", static_cast<double>(results.size()));
  summary.add("points flagged", static_cast<double>(flagged));
  std::vector<double> qs;
  std::vector<analysis::LoopAnalysis> loops;
  int index = 0;
  for (const auto& [q, curve] : by_q) {
    std::vector<analysis::StatePoint> points;
    for (const auto& [n0, values] : curve) points.push_back({n0, values});
    h5::Handle g = out.group("/analysis/q" + std::to_string(index++));
    h5::set_attribute(g.get(), "q", q);
    analysis::LoopAnalysis a;
    try {
      a = analysis::analyse_loop(points, s.loop);
    } catch (const std::invalid_argument& e) {
      std::printf("q %g: not analysed: %s\n", q, e.what());
      h5::set_attribute(g.get(), "not_analysed", std::string(e.what()));
      continue;
    }
    const analysis::LoopShape& shape = a.shape;
    std::printf("q %g: loop %s (steepest slope %.4g +- %.2g at n0 = %.4g; bootstrap share with a loop %.2f)\n", q,
                shape.loop ? "yes" : "no", shape.steepest_slope, shape.steepest_slope_error, shape.steepest_n0,
                a.loop_share);
    h5::set_attribute(g.get(), "loop", std::int64_t(shape.loop));
    h5::set_attribute(g.get(), "steepest_slope", shape.steepest_slope);
    h5::set_attribute(g.get(), "steepest_slope_error", shape.steepest_slope_error);
    h5::set_attribute(g.get(), "steepest_n0", shape.steepest_n0);
    h5::set_attribute(g.get(), "loop_share", a.loop_share);
    h5::write_array(g.get(), "fit_coefficients",
                    std::vector<double>(a.fit.coefficients.data(), a.fit.coefficients.data() + a.fit.coefficients.size()));
    h5::set_attribute(g.get(), "fit_centre", a.fit.centre);
    h5::set_attribute(g.get(), "fit_scale", a.fit.scale);
    h5::set_attribute(g.get(), "fit_chi2", a.fit.chi2);
    h5::set_attribute(g.get(), "fit_dof", std::int64_t(a.fit.dof));
    if (shape.loop) {
      std::printf("  spinodals %s, %s; Maxwell n0 %s\n", with_error(a.spinodal_low).c_str(),
                  with_error(a.spinodal_high).c_str(), with_error(a.maxwell).c_str());
      for (const auto& [name, e] : {std::pair{"spinodal_low", a.spinodal_low}, {"spinodal_high", a.spinodal_high},
                                    {"maxwell", a.maxwell}}) {
        h5::set_attribute(g.get(), name, e.value);
        h5::set_attribute(g.get(), std::string(name) + "_error", e.error);
      }
      if (shape.coexistence_found) {
        std::printf("  coexistence %s, %s at p_xx %s\n", with_error(a.coexistence_low).c_str(),
                    with_error(a.coexistence_high).c_str(), with_error(a.coexistence_pressure).c_str());
        for (const auto& [name, e] : {std::pair{"coexistence_low", a.coexistence_low},
                                      {"coexistence_high", a.coexistence_high},
                                      {"coexistence_pressure", a.coexistence_pressure}}) {
          h5::set_attribute(g.get(), name, e.value);
          h5::set_attribute(g.get(), std::string(name) + "_error", e.error);
        }
      } else {
        std::printf("  coexistence: outside the sweep's densities\n");
      }
    }
    qs.push_back(q);
    loops.push_back(a);
  }
  const analysis::CriticalPoint c = analysis::critical_point(qs, loops);
  if (c.bracketed) {
    summary.add("critical q", with_error(c.q));
    summary.add("critical n0", with_error(c.n0));
  } else {
    summary.add("critical point", std::string("not bracketed by the sweep's q"));
  }
}

}  // namespace

int main(int argc, char** argv) {
  SceneOptions o;
  SweepOptions s;
  PointPlan plan;
  bool overwrite = false, resume = false, quiet = false;
  std::size_t max_points = 0;
  CLI::App app("shaker-eos: equation of state p_xx(n0) of the vibrated box and its van der Waals loop", "shaker-eos");
  app.add_option("--n0", s.n0, "densities N / (Lx Ly)");
  app.add_option("--q", s.q, "dissipations (restitution 1 - 2 q)");
  app.add_option("--seeds", s.seeds, "independent runs per point")->capture_default_str();
  app.add_option("--first-seed", s.first_seed, "seed of the first run of each point")->capture_default_str();
  app.add_option("--jobs", s.jobs, "points run at once on this machine, each serial (0: all cores)")
      ->capture_default_str();
  app.add_option("--preset", s.preset, "fast (Ly = 50, event-driven, minutes) or paper (Ly = 100, the paper's q)");
  app.add_option("--engine", o.engine, "dem or ed")->check(CLI::IsMember({"dem", "ed"}))->capture_default_str();
  app.add_option("--lx", o.lx, "box width (narrow: no phase separation)")->capture_default_str();
  app.add_option("--ly", o.ly, "box height")->capture_default_str();
  app.add_option("--tc", o.tc, "dem: contact time")->capture_default_str();
  app.add_option("--steps-per-contact", o.steps_per_contact, "dem: time steps per contact")->capture_default_str();
  app.add_option("--tc-model-time", o.tc_model_time, "ed: TC model time")->capture_default_str();
  app.add_option("--transient", plan.transient_collisions, "collisions per disk before measuring")
      ->capture_default_str();
  app.add_option("--collisions", plan.measured_collisions, "collisions per disk measured")->capture_default_str();
  app.add_option("--block", plan.block, "time units per block of the within-run error")->capture_default_str();
  app.add_option("--degree", s.loop.degree, "degree of the polynomial fitted to p_xx(n0)")->capture_default_str();
  app.add_option("--significance", s.loop.significance, "standard errors of negative slope that make a loop")
      ->capture_default_str();
  app.add_option("--out", o.out, "output HDF5 file")->required();
  app.add_flag("--overwrite", overwrite, "replace an existing result once the sweep completes");
  app.add_flag("--resume", resume, "continue an interrupted sweep, skipping the points it has");
  app.add_flag("--quiet", quiet, "no progress on stderr");
  app.add_option("--max-points", max_points,
                 "stop, as SIGINT would, once this many points have run (0: no limit); continue with --resume");
  try {
    app.parse(argc, argv);
    if (!s.preset.empty()) {
      // The preset's values, then the command line again over them: every flag given
      // overrides the preset.
      apply_preset(s.preset, s, o, plan);
      app.clear();
      app.parse(argc, argv);
    }
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);
    std::fprintf(stderr, "shaker-eos: error: %s\n", e.what());
    return 2;
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "shaker-eos: error: %s\n", e.what());
    return 1;
  }
  try {
    if (s.n0.empty() || s.q.empty()) throw std::invalid_argument("give --n0 and --q lists, or a --preset");
    if (s.seeds < 2) throw std::invalid_argument("--seeds " + std::to_string(s.seeds) + ": errors need at least 2");
    if (s.jobs < 0) throw std::invalid_argument("--jobs " + std::to_string(s.jobs) + " must not be negative");
    for (const auto& [v, name] : {std::pair{plan.transient_collisions, "--transient"},
                                  {plan.measured_collisions, "--collisions"}, {plan.block, "--block"}})
      if (!std::isfinite(v) || v < 0 || (v == 0 && std::string(name) == "--block"))
        throw std::invalid_argument(std::string(name) + " " + format_number(v) + " must be finite and positive");
    o.t_end = 10, o.t_equil = 0, o.sample_every = plan.sample_every, o.rho_every = 10;
    const std::vector<SweepPoint> all = sweep_points(s.q, s.n0, s.first_seed, s.seeds);
    for (const SweepPoint& p : all) validate(point_options(o, p));  // every point's box, before any work

    install_stop_handlers();  // before any file exists, as in every scene
    const RunFiles files = RunFiles::claim(o.out, resume, overwrite);
    const std::string identity = describe(s, o, plan);
    std::unique_ptr<RunOutput> out;
    std::vector<PointResult> results;
    if (resume) {
      // The checkpoint holds the rows of every point finished before it: a point whose row
      // was flushed after it (killed in between) is run again.
      const LoadedCheckpoint saved = read_checkpoint(files.checkpoint());
      if (saved.config != identity)
        throw std::invalid_argument("--resume: the stopped sweep was " + saved.config + "; this one is " + identity);
      out = RunOutput::resume(files.out());
      out->truncate(saved.output_rows);
      results = read_results(*out);
    } else {
      out = std::make_unique<RunOutput>(files.out(), RunFiles::new_run_id());
      h5::Handle root = out->group("/");
      h5::set_attribute(root.get(), "sweep", identity);
    }
    std::vector<SweepPoint> todo;
    for (const SweepPoint& p : all) {
      const bool have = std::any_of(results.begin(), results.end(), [&](const PointResult& r) {
        return r.seed == p.seed && std::abs(r.q - p.q) <= 1e-12 * p.q + 1e-15 &&
               std::abs(r.n0 - point_options(o, p).density()) <= 1e-12;
      });
      if (!have) todo.push_back(p);
    }
    const int jobs = s.jobs > 0 ? s.jobs : tbb::info::default_concurrency();
    if (!quiet)
      std::fprintf(stderr, "shaker-eos: %zu points (%zu to run) on %d jobs\n", all.size(), todo.size(), jobs);
    std::size_t finished = 0;
    const bool complete = run_points(o, plan, todo, std::min<int>(jobs, std::max<std::size_t>(1, todo.size())),
                                     [&](const PointResult& r) {
                                       append_result(*out, r);
                                       out->flush();
                                       write_checkpoint(files.checkpoint(), identity, out->row_counts(),
                                                        save_sweep_state);
                                       results.push_back(r);
                                       ++finished;
                                       if (!quiet)
                                         std::fprintf(stderr,
                                                      "  [%zu/%zu] q %g n0 %.4g seed %llu: pxx %.5g, T %.4g%s%s (%.1f s)\n",
                                                      finished, todo.size(), r.q, r.n0, (unsigned long long)r.seed,
                                                      r.pxx, r.temperature, r.stationary ? "" : ", not stationary",
                                                      r.homogeneous ? "" : ", inhomogeneous along x", r.wall_seconds);
                                     },
                                     [&] { return stop_requested() || (max_points > 0 && finished >= max_points); });
    if (!complete) {
      std::fprintf(stderr, "shaker-eos: stopped with %zu of %zu points; continue with: shaker-eos --out %s --resume "
                   "(and the same lists)\n", results.size(), all.size(), o.out.c_str());
      return 130;
    }
    Summary summary;
    analyse(results, s, *out, summary);
    {
      h5::Handle g = out->group("/summary");
      summary.write(g.get());
    }
    summary.print(stdout);
    out->finish();
    std::filesystem::remove(files.checkpoint());
    std::printf("output: %s\n", files.out().c_str());
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "shaker-eos: error: %s\n", e.what());
    return 1;
  }
}
