// shaker-normal-form-diagram: the phase diagram of the normal form (the paper's Fig. 5b).
// Every (eps, mean u) of the grid is probed twice (continuum/normal_form_stability.hpp):
// from small noise, and from small noise plus a finite nucleus of the other phase. A cell
// is unstable when noise separates it, metastable when only the nucleus does, stable when
// neither; each is set beside what the mean-field spinodal eps = -3 u^2 and coexistence
// eps = -u^2 predict, and the cells where the run and the lines differ are listed.
#include <CLI/CLI.hpp>
#include <tbb/info.h>

#include <cmath>
#include <cstdio>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "common/job_pool.hpp"
#include "common/output_flags.hpp"
#include "common/row_run.hpp"
#include "common/run_scene.hpp"
#include "finite_rates.hpp"
#include "shaker/continuum/normal_form_stability.hpp"
#include "shaker/io/h5_file.hpp"

using namespace shaker;
using namespace shaker::continuum;

namespace {

constexpr const char* program = "shaker-normal-form-diagram";

struct Options {
  std::vector<double> eps, mean;
  double nu = 2, length = 5400, dt = 2;
  // Half shaker-normal-form's grid: dx = 10.5 resolves the interfaces (width ~ 1.4 /
  // sqrt|eps| >= 44 on the default rows) well enough to tell the classes apart, at half
  // the cost of each of the diagram's 256 runs.
  std::size_t points = 512;
  StabilityProbe probe;
  int jobs = 0;
  bool check = false;
  std::string out;
  bool overwrite = false, resume = false, quiet = false;
  std::size_t max_cells = 0;
};

// The paper's eps = -6.6e-4 among rows from -1e-3 to +1e-4, and means across both lines
// at every row: 8 x 16 cells, the paper's domain, viscosity and run length.
void default_grid(Options& o) {
  if (o.eps.empty()) o.eps = {-1e-3, -8e-4, -6.6e-4, -5e-4, -3.5e-4, -2e-4, -1e-4, 1e-4};
  if (o.mean.empty())
    for (int k = 1; k <= 16; ++k) o.mean.push_back(0.0025 * k);
}

struct Cell {
  double eps = 0, mean = 0;
  ProbeResult probe;
};

std::string describe(const Options& o) {
  std::ostringstream d;
  d.precision(17);
  d << "nu=" << o.nu << " length=" << o.length << " points=" << o.points << " dt=" << o.dt
    << " t_end=" << o.probe.t_end << " noise=" << o.probe.noise << " seed=" << o.probe.seed
    << " nucleus_lengths=" << o.probe.nucleus_lengths << " eps=";
  for (double v : o.eps) d << v << ",";
  d << " mean=";
  for (double v : o.mean) d << v << ",";
  return d.str();
}

void append(RunOutput& out, const Cell& c) {
  out.append("/cells/eps", c.eps);
  out.append("/cells/mean", c.mean);
  out.append("/cells/stability", double(static_cast<int>(c.probe.stability)));
  out.append("/cells/predicted", double(static_cast<int>(predicted_stability(c.eps, c.mean))));
  out.append("/cells/bubbles_from_noise", double(c.probe.bubbles_from_noise));
  out.append("/cells/bubbles_from_nucleus", double(c.probe.bubbles_from_nucleus));
  out.append("/cells/u_min_noise", c.probe.u_min_noise);
  out.append("/cells/u_max_noise", c.probe.u_max_noise);
  out.append("/cells/dt", c.probe.dt);
}

std::vector<Cell> read_cells(const RunOutput& out) {
  const auto rows = out.row_counts();
  const auto it = rows.find("/cells/eps");
  const std::size_t n = it == rows.end() ? 0 : it->second;
  std::vector<Cell> cells(n);
  if (n == 0) return cells;
  auto column = [&](const char* name) { return h5::read_doubles(out.file(), std::string("/cells/") + name, n); };
  const auto eps = column("eps"), mean = column("mean"), stability = column("stability"),
             noise = column("bubbles_from_noise"), nucleus = column("bubbles_from_nucleus"),
             u_min = column("u_min_noise"), u_max = column("u_max_noise"), dt = column("dt");
  for (std::size_t i = 0; i < n; ++i)
    cells[i] = {eps[i], mean[i],
                {.stability = static_cast<Stability>(int(stability[i])),
                 .bubbles_from_noise = std::size_t(noise[i]),
                 .bubbles_from_nucleus = std::size_t(nucleus[i]),
                 .u_min_noise = u_min[i],
                 .u_max_noise = u_max[i],
                 .dt = dt[i]}};
  return cells;
}

void validate(const Options& o) {
  for (double e : o.eps)
    require(std::isfinite(e) && e != 0, "--eps " + format_number(e) + " must be finite and not 0");
  for (double m : o.mean) require(std::isfinite(m), "--mean " + format_number(m) + " must be finite");
  require(std::isfinite(o.nu) && o.nu >= 0, "--nu " + format_number(o.nu) + " must not be negative");
  require(std::isfinite(o.length) && o.length > 0, "--length " + format_number(o.length) + " must be positive");
  require(o.points >= 8 && o.points % 2 == 0 && o.points <= (std::size_t(1) << 20),
          "--points " + std::to_string(o.points) + " must be even, from 8 to 2^20");
  require(std::isfinite(o.dt) && o.dt > 0, "--dt " + format_number(o.dt) + " must be positive");
  require(std::isfinite(o.probe.t_end) && o.probe.t_end > 0 && o.probe.t_end / o.dt < 1e12,
          "--t-end " + format_number(o.probe.t_end) + " must be positive and under 1e12 steps");
  require(std::isfinite(o.probe.noise) && o.probe.noise > 0,
          "--noise " + format_number(o.probe.noise) + " must be positive (the small noise each cell is probed with)");
  require(std::isfinite(o.probe.nucleus_lengths) && o.probe.nucleus_lengths > 0,
          "--nucleus-lengths " + format_number(o.probe.nucleus_lengths) + " must be positive");
  require(o.jobs >= 0, "--jobs " + std::to_string(o.jobs) + " must not be negative");
  // A cell whose amplitude needs a far shorter step than --dt would run for hours or for
  // ever: at most 1e9 steps a run (the default grid takes 1.75e5).
  for (double e : o.eps)
    require_finite_rates({.eps = e, .nu = o.nu, .length = o.length, .points = o.points, .dt = o.dt});
  for (double e : o.eps)
    for (double m : o.mean) {
      const NormalFormParameters p{.eps = e, .nu = o.nu, .length = o.length, .points = o.points, .dt = o.dt};
      const double dt = probe_time_step(p, m, o.probe);
      if (dt == o.dt)
        require(o.probe.t_end / dt <= 1e9, "--dt " + format_number(dt) + " takes more than 1e9 steps to --t-end " +
                                               format_number(o.probe.t_end) + " in each run of a cell");
      require(dt > 0 && o.probe.t_end / dt <= 1e9,
              "--mean " + format_number(m) + " at --eps " + format_number(e) + " is stable only with a step of " +
                  format_number(dt) + ", more than 1e9 steps to --t-end " + format_number(o.probe.t_end));
    }
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  CLI::App app(std::string(program) +
                   ": the phase diagram of the normal form (Fig. 5b): each (eps, mean u) probed from small noise "
                   "and from a finite nucleus, against the spinodal and coexistence lines",
               program);
  app.add_option("--eps", o.eps, "control parameters (default: -1e-3 to 1e-4, the paper's -6.6e-4 among them)");
  app.add_option("--mean", o.mean, "means of u (default: 0.0025 to 0.04)");
  app.add_option("--nu", o.nu, "viscosity")->capture_default_str();
  app.add_option("--length", o.length, "periodic domain")->capture_default_str();
  app.add_option("--points", o.points, "grid points (even)")->check(uint64_validator())->capture_default_str();
  app.add_option("--dt", o.dt, "time step (lowered to half the stability limit where it is beyond it)")
      ->capture_default_str();
  app.add_option("--t-end", o.probe.t_end, "length of each probe run")->capture_default_str();
  app.add_option("--noise", o.probe.noise, "small noise: uniform in [-noise, noise] per grid value")
      ->capture_default_str();
  app.add_option("--seed", o.probe.seed, "seed of the noise")->check(uint64_validator())->capture_default_str();
  app.add_option("--nucleus-lengths", o.probe.nucleus_lengths,
                 "width of the nucleus (a dip to the other phase) in gradient lengths 1 / sqrt|eps|")
      ->capture_default_str();
  app.add_option("--jobs", o.jobs, "cells probed at once (0: all cores)")->capture_default_str();
  add_output_flags(app, o.out, o.overwrite, o.resume, o.quiet, "diagram");
  add_check_flag(app, o.check);
  app.add_option("--max-cells", o.max_cells, "stop, as SIGINT would, after this many cells (0: no limit)")
      ->check(uint64_validator());
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);
    std::fprintf(stderr, "%s: error: %s\n", program, e.what());
    return 2;
  }
  try {
    default_grid(o);
    validate(o);
    if (o.check) {
      print_checked(program, std::to_string(o.eps.size() * o.mean.size()) + " cells");
      return 0;
    }
    install_stop_handlers();  // before any file exists, as in every scene
    RowRun run(o.out, o.resume, o.overwrite, describe(o));
    std::vector<Cell> cells = o.resume ? read_cells(run.output()) : std::vector<Cell>{};
    std::vector<Cell> todo;
    for (double e : o.eps)
      for (double m : o.mean) {
        bool have = false;
        for (const Cell& c : cells) have = have || (c.eps == e && c.mean == m);
        if (!have) todo.push_back({e, m, {}});
      }
    const int jobs = o.jobs > 0 ? o.jobs : tbb::info::default_concurrency();
    if (!o.quiet)
      std::fprintf(stderr, "%s: %zu cells (%zu to probe) on %d jobs\n", program, o.eps.size() * o.mean.size(),
                   todo.size(), jobs);
    std::size_t probed = 0;
    const bool complete = run_jobs<Cell>(
        todo.size(), std::min<int>(jobs, std::max<std::size_t>(1, todo.size())),
        [&](std::size_t k) {
          Cell c = todo[k];
          const NormalFormParameters p{.eps = c.eps, .nu = o.nu, .length = o.length, .points = o.points, .dt = o.dt};
          c.probe = probe_stability(p, c.mean, o.probe);
          return c;
        },
        [&](Cell& c) {
          append(run.output(), c);
          run.commit();
          cells.push_back(c);
          ++probed;
          if (!o.quiet)
            std::fprintf(stderr, "  [%zu/%zu] eps %g mean %g: %s (lines: %s; bubbles from noise %zu, nucleus %zu)\n",
                         probed, todo.size(), c.eps, c.mean, name(c.probe.stability),
                         name(predicted_stability(c.eps, c.mean)), c.probe.bubbles_from_noise,
                         c.probe.bubbles_from_nucleus);
        },
        [&] { return stop_requested() || (o.max_cells > 0 && probed >= o.max_cells); });
    if (!complete) {
      std::fprintf(stderr, "%s: stopped with %zu of %zu cells; continue with the same flags and --resume\n", program,
                   cells.size(), o.eps.size() * o.mean.size());
      return 130;
    }
    Summary summary;
    std::size_t counts[3] = {0, 0, 0}, agree = 0;
    for (const Cell& c : cells) {
      ++counts[static_cast<int>(c.probe.stability)];
      if (c.probe.stability == predicted_stability(c.eps, c.mean)) {
        ++agree;
      } else {
        std::printf("differs: eps %g mean %g: %s, the lines say %s\n", c.eps, c.mean, name(c.probe.stability),
                    name(predicted_stability(c.eps, c.mean)));
      }
    }
    summary.add("cells", double(cells.size()));
    summary.add("stable", double(counts[0]));
    summary.add("metastable", double(counts[1]));
    summary.add("unstable", double(counts[2]));
    summary.add("as the lines predict", double(agree));
    {
      h5::Handle g = run.output().group("/summary");
      summary.write(g.get());
    }
    summary.print(stdout);
    run.finish();
    std::printf("output: %s\n", run.path().c_str());
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: error: %s\n", program, e.what());
    return 1;
  }
}
