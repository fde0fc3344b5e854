// shaker-bench-throughput: particle-steps/s and collisions/s of the DEM in the paper's
// geometry (Ly = 100, q = 0.02) for given N, densities n0 and thread counts, with the
// neighbor build, forces, walls and integration timed apart, and the engine's memory per
// disk. Medians over --repeat runs; thread counts are interleaved within each repeat so
// their ratio is taken in one run.
#include <CLI/CLI.hpp>
#include <tbb/global_control.h>
#include <tbb/info.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <map>
#include <numeric>
#include <vector>

#include "support/bench_flags.hpp"
#include "support/paper_scene.hpp"
#include "support/report.hpp"
#include "shaker/util/parallel.hpp"

using namespace shaker;
using namespace shaker::bench;

namespace {

// What one parallel region of `threads` tasks costs beyond its work, when each task works
// for `work` seconds (a step's length: the sweep is one such region per step): the start
// of the tasks on the other threads and the join. The median of batches, so that a
// preempted batch does not count. Under the caller's thread limit; 0 for one thread.
double region_overhead_seconds(int threads, double work) {
  if (threads < 2) return 0;
  auto busy = [work] {
    const auto t0 = std::chrono::steady_clock::now();
    while (std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() < work) {
    }
  };
  constexpr int batches = 11;
  const int per_batch = std::max(10, static_cast<int>(2e-3 / work));
  std::vector<double> batch(batches);
  for (double& b : batch) {
    const auto t0 = std::chrono::steady_clock::now();
    for (int k = 0; k < per_batch; ++k) for_each_task(static_cast<std::size_t>(threads), [&](std::size_t) { busy(); });
    b = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() / per_batch - work;
  }
  std::nth_element(batch.begin(), batch.begin() + batches / 2, batch.end());
  return std::max(0.0, batch[batches / 2]);
}

struct Sample {
  double wall = 0, particle_steps_per_s = 0, collisions_per_s = 0, bytes_per_disk = 0;
  double region_seconds = 0;  // a parallel region's cost beyond its work (one per step)
  double regions_per_step = 0;  // parallel regions started (forks and joins), list builds included
  PhaseTimes phases;
  std::uint64_t builds = 0;
  double skin_end = 0;  // the skin of the last list (the adapted one with --adapt-skin)
};

template <class Law>
Sample measure(const PaperScene& s, const Particles& start, int threads, std::uint64_t steps) {
  tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
  const std::size_t n = start.size();
  BoxEngine<Law> e(s.settings(n), s.law<Law>(), start, s.thermal_bottom(), s.elastic_top());
  const std::uint64_t regions_before = parallel_regions_started();
  const auto t0 = std::chrono::steady_clock::now();
  e.run(steps);
  Sample r;
  r.regions_per_step = double(parallel_regions_started() - regions_before) / double(steps);
  r.wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  r.particle_steps_per_s = double(steps) * n / r.wall;
  r.collisions_per_s = e.ledger().pairs.contacts_begun / r.wall;
  r.bytes_per_disk = double(e.memory_bytes()) / n;
  r.phases = e.phase_times();
  r.builds = e.ledger().neighbor_builds;
  r.skin_end = e.settings().skin;
  r.region_seconds = region_overhead_seconds(threads, r.wall / static_cast<double>(steps));
  return r;
}

}  // namespace

static int run(int argc, char** argv) {
  CLI::App app{"shaker-bench-throughput: DEM throughput in the paper's geometry", "shaker-bench-throughput"};
  BenchFlags flags;
  flags.threads.resize(tbb::info::default_concurrency());
  std::iota(flags.threads.begin(), flags.threads.end(), 1);
  flags.threads_help = "thread counts (default 1 .. all cores)";
  flags.particle_steps = 2e8;
  flags.takes.contact = true;
  flags.add_to(app);
  std::string contact_law = std::string(LinearSpringDashpot::name);
  add_contact_law_option(app, contact_law);
  bool adapt_skin = false;
  app.add_flag("--adapt-skin", adapt_skin, "the skin chosen at each list build, from --skin on, as in shaker-box");
  double prune_shell = -1;
  app.add_option("--prune-shell", prune_shell,
                 "the shell of the list entries each step scans (diameters; the same trajectory for any): "
                 "negative chooses it, 0 scans every entry")
      ->capture_default_str();
  if (const auto status = parse_bench_flags(app, flags, argc, argv)) return *status;
  PaperScene base;
  base.tc = flags.tc, base.steps_per_contact = flags.steps_per_contact, base.skin = flags.skin;
  base.contact_law = contact_law;
  base.adapt_skin = adapt_skin;
  base.prune_shell = prune_shell;
  const std::vector<int>& threads = flags.threads;
  const int repeat = flags.repeat;
  const double particle_steps = flags.particle_steps, t_relax = flags.t_relax;

  print_build_line("shaker-bench-throughput");
  std::printf("# t_c %g, %g steps per contact (dt %g), %s contacts, skin %g%s%s\n", base.tc, base.steps_per_contact,
              base.dt(), contact_law.c_str(), base.skin, adapt_skin ? " adapted from its first build on" : "",
              prune_shell == 0  ? ", every entry scanned"
              : prune_shell > 0 ? (", entries pruned to a shell of " + std::to_string(prune_shell)).c_str()
                                : "");
  std::printf("%8s %6s %7s %12s %11s %9s %6s %7s %7s %7s %7s %7s %8s %8s %10s %10s\n", "N", "n0", "threads",
              "p-steps/s", "coll/s", "s/t-unit", "eff", "integ%", "walls%", "neigh%", "force%", "idle%", "region%",
              "regions", "steps/bld", "bytes/disk");
  nlohmann::json results = nlohmann::json::array();
  for (const double n0 : flags.n0)
    for (const std::size_t n : flags.n) {
      PaperScene scene = base;
      scene.n0 = n0;
      const Particles start = steady_state(scene, n, t_relax, flags.cache);
      // At least 1000 steps, so that every run includes several list builds.
      const auto steps = std::max<std::uint64_t>(1000, static_cast<std::uint64_t>(particle_steps / n));
      std::map<int, std::vector<Sample>> runs;
      for (int r = 0; r < repeat; ++r)
        for (const int t : threads)
          runs[t].push_back(scene.with_law([&](auto law) {
            return measure<typename decltype(law)::type>(scene, start, t, steps);
          }));
      double base_rate = 0;
      for (const int t : threads) {
        const auto& rs = runs[t];
        const double p = median_of(rs, [](const Sample& s) { return s.particle_steps_per_s; });
        const double c = median_of(rs, [](const Sample& s) { return s.collisions_per_s; });
        auto share = [&](double PhaseTimes::*phase) {
          return median_of(rs, [&](const Sample& s) { return 100 * s.phases.*phase / s.phases.total(); });
        };
        if (t == threads.front()) base_rate = p / t;
        const double eff = p / (base_rate * t);
        const double per_time_unit = n / (scene.dt() * p);  // wall seconds per unit of simulated time
        const double steps_per_build = double(steps) / rs.front().builds;
        const double bytes = rs.front().bytes_per_disk;
        // The sweep's region against the wall time of a step.
        const double region = median_of(rs, [](const Sample& s) { return s.region_seconds; });
        const double region_share = region * p / n;
        // Regions per step: the same in every repeat (the sweep's is one region whatever the
        // timing), so the first run's.
        const double regions = rs.front().regions_per_step;
        std::printf("%8zu %6.3g %7d %12.4g %11.4g %9.3g %6.3f %7.1f %7.1f %7.1f %7.1f %7.1f %8.1f %8.2f %10.1f %10.0f\n",
                    n, n0, t, p, c, per_time_unit, eff, share(&PhaseTimes::integrate), share(&PhaseTimes::walls),
                    share(&PhaseTimes::neighbors), share(&PhaseTimes::forces), share(&PhaseTimes::idle),
                    100 * region_share, regions, steps_per_build, bytes);
        const double skin_end = median_of(rs, [](const Sample& s) { return s.skin_end; });
        if (adapt_skin) std::printf("# N = %zu, %d threads: adapted skin %.3f at the end\n", n, t, skin_end);
        results.push_back({{"n", n}, {"n0", n0}, {"threads", t}, {"particle_steps_per_s", p},
                           {"collisions_per_s", c}, {"wall_seconds_per_time_unit", per_time_unit},
                           {"efficiency", eff}, {"integrate_share", share(&PhaseTimes::integrate) / 100},
                           {"walls_share", share(&PhaseTimes::walls) / 100},
                           {"neighbors_share", share(&PhaseTimes::neighbors) / 100},
                           {"forces_share", share(&PhaseTimes::forces) / 100},
                           {"idle_share", share(&PhaseTimes::idle) / 100},
                           {"parallel_region_seconds", region}, {"parallel_region_share", region_share},
                           {"parallel_regions_per_step", regions},
                           {"steps_per_build", steps_per_build}, {"bytes_per_disk", bytes}, {"steps", steps},
                           {"skin_end", skin_end},
                           {"repeats", repeat}});
      }
    }
  write_report(flags.json, "throughput",
               {{"q", base.q}, {"ly", base.ly}, {"tc", base.tc}, {"steps_per_contact", base.steps_per_contact},
                {"contact_law", contact_law},
                {"skin", base.skin}, {"adapt_skin", adapt_skin}, {"prune_shell", prune_shell}, {"t_relax", t_relax},
                {"particle_steps", particle_steps}},
               results);
  return 0;
}

int main(int argc, char** argv) {
  return shaker::bench::run_benchmark("shaker-bench-throughput", [&] { return run(argc, argv); });
}
