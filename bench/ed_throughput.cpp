// shaker-bench-ed: collisions/s, events/s and memory per disk of the event-driven
// reference in the paper's geometry (Ly = 100, q = 0.02) at densities n0, from a state it
// relaxed itself for --t-relax (a 1536-disk tile laid along x as in the DEM benchmarks:
// the DEM's soft overlaps are not a hard-disk state; every disk's velocity then turned to
// a direction of its own, see unsynchronized()), and where the events go: the share
// of cell exits, the entries that came due with their partner moved on (and were
// predicted again) per event, the share of collisions the TC model made elastic. Serial;
// medians over --repeat. `--schedule calendar heap` runs the engine on each future event
// list in turn within every repeat (the textbook indexed binary heap beside the calendar,
// the same trajectory) and prints the ratio of their collision rates.
//
// The relaxation is 2000 time units, not the DEM benchmarks' 600: at t = 600 the tile is
// still changing, and as each measurement spans the time of a fixed number of collisions,
// a larger N measured an earlier stretch of it. At n0 = 0.15, events per collision were
// 3.4 over the 65 time units N = 153600 spans and 2.9 over N = 15360's 650 (5.3 and 3.3
// after a relaxation of 200); after 2000, 2.8-2.9 over either.
#include <CLI/CLI.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <string>
#include <vector>

#include "shaker/ed/ed_engine.hpp"
#include "shaker/init/initial_state.hpp"
#include "shaker/util/counter_rng.hpp"
#include "support/bench_flags.hpp"
#include "support/paper_scene.hpp"
#include "support/report.hpp"

using namespace shaker;
using namespace shaker::bench;

namespace {

// Copies of one tile would collide in step, each event repeated at nearly one time by
// every copy, for as long as chaos takes to part them (~100 time units at n0 = 0.15): no
// gas does that, and it crowds the schedule's time windows. Each disk keeps its position
// and speed and flies off in a direction of its own.
Particles unsynchronized(Particles p) {
  constexpr double two_pi = 6.283185307179586;
  const CounterRng rng{.seed = 1};
  constexpr std::uint64_t counter = 1u << 20;  // clear of initial_state's draws
  for (std::uint32_t i = 0; i < p.size(); ++i) {
    const double speed = std::hypot(p.vx[i], p.vy[i]);
    const double angle = two_pi * rng.uniform(RandomStream::initial_velocities, i, counter);
    p.vx[i] = speed * std::cos(angle);
    p.vy[i] = speed * std::sin(angle);
  }
  return p;
}

}  // namespace

static int run(int argc, char** argv) {
  CLI::App app{"shaker-bench-ed: event-driven reference throughput in the paper's geometry", "shaker-bench-ed"};
  BenchFlags flags;
  flags.takes = {.threads = BenchFlags::absent, .particle_steps = false, .cache = false};
  flags.n_multiple_of = tile_n;
  flags.t_relax = 2000;
  double collisions_target = 5e6;
  std::vector<double> cell_sides{EdSettings{}.cell_side};
  PaperScene base;
  flags.add_to(app);
  app.add_option("--collisions", collisions_target, "collisions per measurement")->capture_default_str();
  app.add_option("--cell-side", cell_sides, "smallest cell sides to measure (diameters, >= 1)")
      ->capture_default_str();
  std::vector<std::string> schedules{"calendar"};
  app.add_option("--schedule", schedules, "future event lists to measure, in turn: calendar (the engine's), heap")
      ->check(CLI::IsMember({"calendar", "heap"}))
      ->capture_default_str();
  if (const auto status = parse_bench_flags(app, flags, argc, argv)) return *status;
  for (const double side : cell_sides)
    if (!(side >= 1 && std::isfinite(side))) {
      std::fprintf(stderr, "shaker-bench-ed: --cell-side %g must be a finite number >= 1\n", side);
      return 2;
    }
  const int repeat = flags.repeat;
  const double t_relax = flags.t_relax;

  print_build_line("shaker-bench-ed (serial)");
  std::printf("%8s %6s %5s %9s %12s %12s %9s %8s %11s %7s %8s %10s\n", "N", "n0", "cell", "schedule", "coll/s",
              "events/s", "s/t-unit", "ev/coll", "bytes/disk", "exits%", "stale/ev", "TC-elastic");
  nlohmann::json results = nlohmann::json::array();
  for (const double n0 : flags.n0) {
    PaperScene scene = base;
    scene.n0 = n0;
    auto settings_for = [&](std::size_t n, double cell_side) {
      EdSettings s{scene.box(n), 1 - 2 * scene.q};
      s.cell_side = cell_side;
      return s;
    };
    const EdSettings tile_settings = settings_for(tile_n, EdSettings{}.cell_side);
    EdEngine relax(tile_settings, initial_state({tile_n, 1.0, scene.seed}, tile_settings.box));
    relax.advance_to(t_relax);
    // Collision rate per disk of the relaxed tile, to size each measurement.
    const double rate = 2.0 * relax.ledger().pairs.contacts_begun / (tile_n * t_relax);
    for (const std::size_t n : flags.n) {
      for (const double cell_side : cell_sides) {
        struct Figures {
          std::vector<double> cps, eps, tus, bytes, exits, stale, elastic;
        };
        std::map<std::string, Figures> by_schedule;
        // One measurement of an engine type: every schedule from the same start, over the same span.
        auto measure = [&]<class Engine>(Figures& f) {
          Engine e(settings_for(n, cell_side), unsynchronized(tiled(relax.particles(), scene.lx(tile_n), n / tile_n)));
          const double t_run = 2 * collisions_target / (rate * n);
          e.advance_to(1);  // queue warm
          const auto c0 = e.ledger().pairs.contacts_begun;
          const auto e0 = e.events();
          const EdEventCounts k0 = e.event_counts();
          const auto start = std::chrono::steady_clock::now();
          e.advance_to(1 + t_run);
          const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
          const EdEventCounts& k = e.event_counts();
          const double collisions = double(e.ledger().pairs.contacts_begun - c0), events = double(e.events() - e0);
          f.cps.push_back(collisions / wall);
          f.eps.push_back(events / wall);
          f.exits.push_back(double(k.cell_exits - k0.cell_exits) / events);
          f.stale.push_back(double(k.stale_events - k0.stale_events) / events);
          f.elastic.push_back(double(k.made_elastic - k0.made_elastic) / collisions);
          f.tus.push_back(wall / t_run);
          f.bytes.push_back(double(e.memory_bytes()) / n);
        };
        for (int r = 0; r < repeat; ++r)
          for (const std::string& schedule : schedules) {
            if (schedule == "heap")
              measure.template operator()<HeapEdEngine>(by_schedule[schedule]);
            else
              measure.template operator()<EdEngine>(by_schedule[schedule]);
          }
        // The calendar against the heap per repeat (the two ran back to back), then the median.
        double calendar_over_heap = 0;
        if (by_schedule.count("calendar") && by_schedule.count("heap")) {
          std::vector<double> ratio;
          const Figures &cal = by_schedule["calendar"], &heap = by_schedule["heap"];
          for (std::size_t r = 0; r < cal.cps.size(); ++r) ratio.push_back(cal.cps[r] / heap.cps[r]);
          calendar_over_heap = median(ratio);
        }
        for (const std::string& schedule : schedules) {
          const Figures& f = by_schedule[schedule];
          const double c = median(f.cps), ev = median(f.eps);
          std::printf("%8zu %6.3g %5.3g %9s %12.4g %12.4g %9.3g %8.2f %11.1f %7.1f %8.2f %10.2g\n", n, n0, cell_side,
                      schedule.c_str(), c, ev, median(f.tus), ev / c, median(f.bytes), 100 * median(f.exits),
                      median(f.stale), median(f.elastic));
          nlohmann::json row{{"n", n}, {"n0", n0}, {"cell_side", cell_side}, {"schedule", schedule},
                             {"collisions_per_s", c}, {"events_per_s", ev},
                             {"wall_seconds_per_time_unit", median(f.tus)}, {"bytes_per_disk", median(f.bytes)},
                             {"cell_exit_share", median(f.exits)}, {"stale_pops_per_event", median(f.stale)},
                             {"made_elastic_share", median(f.elastic)}, {"repeats", repeat}};
          if (schedule == "calendar" && calendar_over_heap > 0) row["calendar_over_heap"] = calendar_over_heap;
          results.push_back(row);
        }
        if (calendar_over_heap > 0)
          std::printf("# N = %zu, n0 = %g: the calendar's collisions per second over the heap's: %.3f (median of %d)\n",
                      n, n0, calendar_over_heap, repeat);
      }
    }
  }
  write_report(flags.json, "ed",
               {{"q", base.q}, {"ly", base.ly}, {"t_relax", t_relax}, {"collisions", collisions_target}}, results);
  return 0;
}

int main(int argc, char** argv) {
  return shaker::bench::run_benchmark("shaker-bench-ed", [&] { return run(argc, argv); });
}
