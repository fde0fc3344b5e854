// shaker-bench-throughput: particle-steps/s and collisions/s of the DEM in the paper's
// geometry (Ly = 100, n0 = 0.15, q = 0.02) for given N and thread counts, with the
// neighbor build, forces, walls and integration timed apart. Medians over --repeat runs,
// thread counts interleaved within each repeat so their ratio is taken in one run.
#include <CLI/CLI.hpp>
#include <tbb/global_control.h>
#include <tbb/info.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <vector>

#include "shaker/contact/restitution_calibration.hpp"
#include "shaker/init/initial_state.hpp"
#include "shaker/sim/dem_engine.hpp"
#include "shaker/util/build_info.hpp"
#include "relaxed_tile.hpp"
#include "shaker/walls/wall_rules.hpp"

using namespace shaker;
using shaker::bench::tile_n;
using shaker::bench::tiled;

namespace {

constexpr PairNeeds box_tallies{true, true, true};  // what shaker-box computes
using Engine = DemEngine<Wall<ThermalRule>, Wall<SpecularRule>, NoBodyForce, box_tallies>;

struct Sample {
  double wall = 0, particle_steps_per_s = 0, collisions_per_s = 0;
  PhaseTimes phases;
  std::uint64_t builds = 0;
};

struct Scene {
  std::size_t n;
  double lx, ly = 100, q = 0.02, tc = 0.01, spc = 20, skin = 0.3;
  std::uint64_t seed = 1;
};

Particles relaxed(const Scene& s, double t_relax) {
  const ContactSpec c{1 - 2 * s.q, s.tc, s.spc};
  const Box box{s.lx, s.ly, false};
  Engine e({box, calibrated_law(c), c.time_step(), s.skin, NeighborMethod::cell_list, 10},
           initial_state({s.n, 1.0, s.seed}, box), {{0.0, 1.0}, {1.0, {s.seed}}}, {{s.ly, -1.0}, {}});
  e.run(static_cast<std::uint64_t>(t_relax / c.time_step()));
  return e.particles();
}

Sample measure(const Scene& s, const Particles& start, int threads, std::uint64_t steps) {
  tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
  const ContactSpec c{1 - 2 * s.q, s.tc, s.spc};
  const Box box{s.lx, s.ly, false};
  Engine e({box, calibrated_law(c), c.time_step(), s.skin, NeighborMethod::cell_list, 10}, start,
           {{0.0, 1.0}, {1.0, {s.seed}}}, {{s.ly, -1.0}, {}});
  const auto t0 = std::chrono::steady_clock::now();
  e.run(steps);
  Sample r;
  r.wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  r.particle_steps_per_s = double(steps) * s.n / r.wall;
  r.collisions_per_s = e.ledger().pairs.contacts_begun / r.wall;
  r.phases = e.phase_times();
  r.builds = e.ledger().neighbor_builds;
  return r;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"shaker-bench-throughput: DEM throughput in the paper's geometry", "shaker-bench-throughput"};
  std::vector<std::size_t> ns{15360, 153600};
  std::vector<int> threads{1, 2};
  double particle_steps = 2e8;
  int repeat = 3;
  double t_relax = 600;
  std::string json;
  double skin = 0.3;
  app.add_option("--skin", skin, "Verlet skin")->capture_default_str();
  app.add_option("--n", ns, "particle counts (Lx = N / (n0 Ly))")->capture_default_str();
  app.add_option("--threads", threads, "thread counts")->capture_default_str();
  app.add_option("--particle-steps", particle_steps, "work per measurement (steps = this / N)")->capture_default_str();
  app.add_option("--repeat", repeat, "repeats; medians are reported")->capture_default_str();
  app.add_option("--t-relax", t_relax, "relaxation before measuring, from the lattice start (of a 1536-disk tile)")
      ->capture_default_str();
  app.add_option("--json", json, "append the results as JSON lines to this file");
  CLI11_PARSE(app, argc, argv);

  std::printf("# shaker %s (%s), %s, %s; %d hardware threads\n", build_version(), build_commit(), build_compiler(),
              build_flags(), tbb::info::default_concurrency());
  std::printf("%8s %7s %14s %12s %8s %8s %8s %8s %8s %10s\n", "N", "threads", "p-steps/s", "coll/s", "eff",
              "integ%", "walls%", "neigh%", "force%", "steps/bld");
  std::ofstream js;
  if (!json.empty()) js.open(json, std::ios::app);
  Scene tile_scene{tile_n, tile_n / (0.15 * 100)};
  tile_scene.skin = skin;
  const Particles tile = relaxed(tile_scene, t_relax);
  for (const std::size_t n : ns) {
    Scene scene{n, n / (0.15 * 100)};
    scene.skin = skin;
    // Tiles of the relaxed box where N allows; otherwise this N relaxes on its own.
    const Particles start = n % tile_n == 0 ? tiled(tile, tile_scene.lx, n / tile_n) : relaxed(scene, t_relax);
    const auto steps = std::max<std::uint64_t>(100, static_cast<std::uint64_t>(particle_steps / n));
    std::map<int, std::vector<Sample>> runs;
    for (int r = 0; r < repeat; ++r)
      for (const int t : threads) runs[t].push_back(measure(scene, start, t, steps));
    double base = 0;
    for (const int t : threads) {
      std::vector<double> ps, cs, fi, fw, fn, ff;
      for (const auto& s : runs[t]) {
        ps.push_back(s.particle_steps_per_s);
        cs.push_back(s.collisions_per_s);
        const double tot = s.phases.total();
        fi.push_back(100 * s.phases.integrate / tot);
        fw.push_back(100 * s.phases.walls / tot);
        fn.push_back(100 * s.phases.neighbors / tot);
        ff.push_back(100 * s.phases.forces / tot);
      }
      const double p = median(ps);
      if (t == threads.front()) base = p / t;
      const double eff = p / (base * t);
      std::printf("%8zu %7d %14.4g %12.4g %8.3f %8.1f %8.1f %8.1f %8.1f %10.1f\n", n, t, p, median(cs), eff,
                  median(fi), median(fw), median(fn), median(ff), double(steps) / runs[t].front().builds);
      if (js)
        js << "{\"bench\":\"throughput\",\"n\":" << n << ",\"threads\":" << t << ",\"particle_steps_per_s\":" << p
           << ",\"collisions_per_s\":" << median(cs) << ",\"efficiency\":" << eff << ",\"commit\":\""
           << build_commit() << "\"}\n";
    }
  }
  return 0;
}
