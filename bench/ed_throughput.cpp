// shaker-bench-ed: collisions/s, events/s and memory per disk of the event-driven
// reference in the paper's geometry (Ly = 100, q = 0.02) at densities n0, from a state it
// relaxed itself for --t-relax (a 1536-disk tile laid along x as in the DEM benchmarks:
// the DEM's soft overlaps are not a hard-disk state). Serial; medians over --repeat.
#include <CLI/CLI.hpp>

#include <chrono>
#include <cstdio>
#include <vector>

#include "shaker/ed/ed_engine.hpp"
#include "shaker/init/initial_state.hpp"
#include "support/bench_flags.hpp"
#include "support/paper_scene.hpp"
#include "support/report.hpp"

using namespace shaker;
using namespace shaker::bench;

static int run(int argc, char** argv) {
  CLI::App app{"shaker-bench-ed: event-driven reference throughput in the paper's geometry", "shaker-bench-ed"};
  BenchFlags flags;
  flags.takes = {.threads = BenchFlags::absent, .particle_steps = false, .cache = false};
  flags.n_multiple_of = tile_n;
  double collisions_target = 5e6;
  PaperScene base;
  flags.add_to(app);
  app.add_option("--collisions", collisions_target, "collisions per measurement")->capture_default_str();
  if (const auto status = parse_bench_flags(app, flags, argc, argv)) return *status;
  const int repeat = flags.repeat;
  const double t_relax = flags.t_relax;

  print_build_line("shaker-bench-ed (serial)");
  std::printf("%8s %6s %12s %12s %9s %8s %11s %11s\n", "N", "n0", "coll/s", "events/s", "s/t-unit", "ev/coll",
              "bytes/disk", "queue/disk");
  nlohmann::json results = nlohmann::json::array();
  for (const double n0 : flags.n0) {
    PaperScene scene = base;
    scene.n0 = n0;
    auto settings_for = [&](std::size_t n) { return EdSettings{scene.box(n), 1 - 2 * scene.q}; };
    const EdSettings tile_settings = settings_for(tile_n);
    EdEngine relax(tile_settings, initial_state({tile_n, 1.0, scene.seed}, tile_settings.box));
    relax.advance_to(t_relax);
    // Collision rate per disk of the relaxed tile, to size each measurement.
    const double rate = 2.0 * relax.ledger().pairs.contacts_begun / (tile_n * t_relax);
    for (const std::size_t n : flags.n) {
      std::vector<double> cps, eps, tus, bytes, queue;
      for (int r = 0; r < repeat; ++r) {
        EdEngine e(settings_for(n), tiled(relax.particles(), scene.lx(tile_n), n / tile_n));
        const double t_run = 2 * collisions_target / (rate * n);
        e.advance_to(1);  // queue warm
        const auto c0 = e.ledger().pairs.contacts_begun;
        const auto e0 = e.events();
        const auto start = std::chrono::steady_clock::now();
        e.advance_to(1 + t_run);
        const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        cps.push_back((e.ledger().pairs.contacts_begun - c0) / wall);
        eps.push_back((e.events() - e0) / wall);
        tus.push_back(wall / t_run);
        bytes.push_back(double(e.memory_bytes()) / n);
        queue.push_back(double(e.queue_size()) / n);
      }
      const double c = median(cps), ev = median(eps);
      std::printf("%8zu %6.3g %12.4g %12.4g %9.3g %8.2f %11.1f %11.2f\n", n, n0, c, ev, median(tus), ev / c,
                  median(bytes), median(queue));
      results.push_back({{"n", n}, {"n0", n0}, {"collisions_per_s", c}, {"events_per_s", ev},
                         {"wall_seconds_per_time_unit", median(tus)}, {"bytes_per_disk", median(bytes)},
                         {"queue_entries_per_disk", median(queue)}, {"repeats", repeat}});
    }
  }
  write_report(flags.json, "ed",
               {{"q", base.q}, {"ly", base.ly}, {"t_relax", t_relax}, {"collisions", collisions_target}}, results);
  return 0;
}

int main(int argc, char** argv) {
  return shaker::bench::run_benchmark("shaker-bench-ed", [&] { return run(argc, argv); });
}
