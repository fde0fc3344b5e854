// shaker-bench-ed: collisions/s, events/s and memory per disk of the event-driven
// reference in the paper's geometry (Ly = 100, n0 = 0.15, q = 0.02), from a state relaxed
// for --t-relax and tiled along x as in shaker-bench-throughput. Medians over --repeat.
#include <CLI/CLI.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <vector>

#include "shaker/ed/ed_engine.hpp"
#include "shaker/init/initial_state.hpp"
#include "relaxed_tile.hpp"
#include "shaker/util/build_info.hpp"

using namespace shaker;
using shaker::bench::tile_n;
using shaker::bench::tiled;

namespace {

constexpr double ly = 100, n0 = 0.15, alpha = 0.96;

EdSettings settings_for(std::size_t n) { return EdSettings{Box{n / (n0 * ly), ly, false}, alpha}; }

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"shaker-bench-ed: event-driven reference throughput in the paper's geometry", "shaker-bench-ed"};
  std::vector<std::size_t> ns{15360, 153600};
  double collisions_target = 5e6;
  int repeat = 3;
  double t_relax = 600;
  app.add_option("--n", ns, "particle counts, multiples of 1536 (Lx = N / (n0 Ly))")->capture_default_str();
  app.add_option("--collisions", collisions_target, "collisions per measurement")->capture_default_str();
  app.add_option("--repeat", repeat, "repeats; medians are reported")->capture_default_str();
  app.add_option("--t-relax", t_relax, "relaxation of the 1536-disk tile")->capture_default_str();
  CLI11_PARSE(app, argc, argv);

  std::printf("# shaker %s (%s), %s, %s; serial\n", build_version(), build_commit(), build_compiler(), build_flags());
  const EdSettings tile_settings = settings_for(tile_n);
  EdEngine relax(tile_settings, initial_state({tile_n, 1.0, 1}, tile_settings.box));
  relax.advance_to(t_relax);
  std::printf("%8s %12s %12s %10s %12s %12s\n", "N", "coll/s", "events/s", "ev/coll", "bytes/disk", "queue/disk");
  for (const std::size_t n : ns) {
    if (n % tile_n) {
      std::fprintf(stderr, "shaker-bench-ed: --n %zu is not a multiple of %zu\n", n, tile_n);
      return 2;
    }
    const EdSettings s = settings_for(n);
    std::vector<double> cps, eps, bytes, queue;
    for (int r = 0; r < repeat; ++r) {
      EdEngine e(s, tiled(relax.particles(), tile_settings.box.lx, n / tile_n));
      // Time per collision: 2 / (N rate), rate ~ 0.29 per disk per unit time here.
      const double t_run = collisions_target / (0.145 * n);
      e.advance_to(1);  // queue warm
      const auto c0 = e.ledger().pairs.contacts_begun;
      const auto e0 = e.events();
      const auto start = std::chrono::steady_clock::now();
      e.advance_to(1 + t_run);
      const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      cps.push_back((e.ledger().pairs.contacts_begun - c0) / wall);
      eps.push_back((e.events() - e0) / wall);
      bytes.push_back(double(e.memory_bytes()) / n);
      queue.push_back(double(e.queue_size()) / n);
    }
    auto median = [](std::vector<double> v) {
      std::sort(v.begin(), v.end());
      return v[v.size() / 2];
    };
    std::printf("%8zu %12.4g %12.4g %10.2f %12.1f %12.2f\n", n, median(cps), median(eps), median(eps) / median(cps),
                median(bytes), median(queue));
  }
  return 0;
}
