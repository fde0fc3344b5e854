// shaker-bench-neighbors: the two neighbor-list builders (cell list, nanoflann k-d tree)
// and the Verlet skin. A larger skin means fewer list builds but longer lists to scan at
// every step; the best skin balances the two and depends on the density and the speeds.
// For each density, builder and skin: particle-steps/s, steps between builds, the cost of
// one build per disk, and list entries per disk; and the same for the skin the engine
// adapts (from the default, --adapt-skin in shaker-box), with the skin it settled at.
// Runs interleaved within each repeat, from one relaxed state per density; medians over
// repeats.
#include <CLI/CLI.hpp>
#include <tbb/global_control.h>

#include <chrono>
#include <cstdio>
#include <map>
#include <tuple>
#include <vector>

#include "support/bench_flags.hpp"
#include "support/paper_scene.hpp"
#include "support/report.hpp"

using namespace shaker;
using namespace shaker::bench;

namespace {

using Engine = BoxEngine<>;

struct Sample {
  double particle_steps_per_s, steps_per_build, build_ns_per_disk, entries_per_disk, neighbor_share;
  double skin_end;  // the last list's skin
};

Sample measure(const PaperScene& s, const Particles& start, std::uint64_t steps) {
  const std::size_t n = start.size();
  Engine e(s.settings(n), s.law(), start, s.thermal_bottom(), s.elastic_top());
  const PhaseTimes before = e.phase_times();
  const auto builds_before = e.ledger().neighbor_builds;
  const auto t0 = std::chrono::steady_clock::now();
  e.run(steps);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const auto builds = e.ledger().neighbor_builds - builds_before;
  const double build_seconds = e.phase_times().neighbors - before.neighbors;
  return {double(steps) * n / wall, double(steps) / std::max<std::uint64_t>(builds, 1),
          builds ? 1e9 * build_seconds / (double(builds) * n) : 0.0,
          double(e.neighbor_list().neighbors.size()) / n, build_seconds / wall, e.settings().skin};
}

const char* method_name(NeighborMethod m) { return m == NeighborMethod::cell_list ? "cells" : "kd-tree"; }

}  // namespace

static int run(int argc, char** argv) {
  CLI::App app{"shaker-bench-neighbors: neighbor-list builders and the Verlet skin", "shaker-bench-neighbors"};
  BenchFlags flags;
  flags.takes = {.n = BenchFlags::one, .threads = BenchFlags::one};
  flags.n = {15360};
  flags.n0 = {0.05, 0.15, 0.3};
  std::vector<double> skins{0.1, 0.15, 0.2, 0.3, 0.5, 0.8};
  flags.add_to(app);
  app.add_option("--skin", skins, "Verlet skins")->capture_default_str();
  if (const auto status = parse_bench_flags(app, flags, argc, argv)) return *status;
  for (const double skin : skins)
    if (!(skin > 0)) {
      std::fprintf(stderr, "shaker-bench-neighbors: --skin %g must be positive\n", skin);
      return 2;
    }
  const std::size_t n = flags.n.front();
  const int threads = flags.threads.front(), repeat = flags.repeat;
  tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);

  print_build_line("shaker-bench-neighbors");
  std::printf("# N = %zu, %d thread(s), %d repeats\n", n, threads, repeat);
  std::printf("%6s %8s %6s %12s %10s %14s %13s %8s %8s\n", "n0", "builder", "skin", "p-steps/s", "steps/bld",
              "ns/disk/build", "entries/disk", "neigh%", "adapted");
  const auto steps = std::max<std::uint64_t>(100, std::uint64_t(flags.particle_steps / n));
  nlohmann::json results = nlohmann::json::array();
  for (const double n0 : flags.n0) {
    PaperScene scene;
    scene.n0 = n0;
    const Particles start = steady_state(scene, n, flags.t_relax, flags.cache);
    // (builder, adapted, skin): an adapted run is keyed by the skin it starts from.
    using Key = std::tuple<NeighborMethod, bool, double>;
    std::map<Key, std::vector<Sample>> runs;
    for (int r = 0; r < repeat; ++r)
      for (const auto method : {NeighborMethod::cell_list, NeighborMethod::kd_tree})
        for (const bool adapt : {false, true})
          for (const double skin : adapt ? std::vector<double>{PaperScene{}.skin} : skins) {
            PaperScene s = scene;
            s.neighbor_method = method;
            s.skin = skin;
            s.adapt_skin = adapt;
            runs[{method, adapt, skin}].push_back(measure(s, start, steps));
          }
    for (const auto& [key, samples] : runs) {
      const auto [method, adapt, skin_start] = key;
      // An init-capture: clang before 16 cannot capture a structured binding.
      auto med = [&samples = samples](double Sample::*field) { return median_of(samples, field); };
      const Sample m{med(&Sample::particle_steps_per_s), med(&Sample::steps_per_build),
                     med(&Sample::build_ns_per_disk), med(&Sample::entries_per_disk), med(&Sample::neighbor_share),
                     med(&Sample::skin_end)};
      const double skin = adapt ? m.skin_end : skin_start;
      std::printf("%6.3g %8s %6.2f %12.4g %10.1f %14.1f %13.3f %8.1f %8s\n", n0, method_name(method), skin,
                  m.particle_steps_per_s, m.steps_per_build, m.build_ns_per_disk, m.entries_per_disk,
                  100 * m.neighbor_share, adapt ? "yes" : "no");
      results.push_back({{"n0", n0}, {"builder", method_name(method)}, {"skin", skin}, {"adapted", adapt},
                         {"particle_steps_per_s", m.particle_steps_per_s}, {"steps_per_build", m.steps_per_build},
                         {"build_ns_per_disk", m.build_ns_per_disk}, {"entries_per_disk", m.entries_per_disk},
                         {"neighbors_share", m.neighbor_share}});
    }
  }
  write_report(flags.json, "neighbors", {{"n", n}, {"threads", threads}, {"steps", steps}, {"repeats", repeat}},
               results);
  return 0;
}

int main(int argc, char** argv) {
  return shaker::bench::run_benchmark("shaker-bench-neighbors", [&] { return run(argc, argv); });
}
