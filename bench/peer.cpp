// shaker-bench-peer: shaker against LAMMPS on the same scene from the same state. The
// paper's geometry (Ly = 100, n0 = 0.15, q = 0.02) relaxed by shaker is written as a
// LAMMPS data file; both codes then run it with the same contact law, time step, skin and
// walls, shaker at each thread count and LAMMPS at as many MPI ranks, interleaved within
// each repeat so that every ratio is taken within one run. LAMMPS runs twice: with the
// thermal bottom wall (a Python callback, bench/lammps/thermal_wall.py) and with both
// walls elastic, the lower bound of its cost. `--fresh-start` runs both from a fresh
// run's lattice instead (disks apart: the first time units of a run, before any cluster
// forms). Skipped, exit 0, without lmp and mpirun.
#include <CLI/CLI.hpp>
#include <tbb/global_control.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <vector>

#include "lammps_scene.hpp"
#include "shaker/init/initial_state.hpp"
#include "support/bench_flags.hpp"
#include "support/paper_scene.hpp"
#include "support/report.hpp"

using namespace shaker;
using namespace shaker::bench;

namespace {

// The dynamics only, as LAMMPS computes it: no collision count, dissipation or virial.
using Engine = DemEngine<LinearSpringDashpot, Wall<ThermalRule>, Wall<SpecularRule>, NoBodyForce, PairNeeds{}>;

double shaker_rate(const PaperScene& s, const Particles& start, int threads, std::uint64_t steps) {
  tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
  Engine e(s.settings(start.size()), s.law(), start, s.thermal_bottom(), s.elastic_top());
  const auto t0 = std::chrono::steady_clock::now();
  e.run(steps);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return double(steps) * start.size() / wall;
}

// The runs of one (N, thread count) cell of the table, one entry per repeat.
struct Cell {
  std::vector<double> shaker, lammps, lammps_elastic, ratio;
  std::map<std::string, std::vector<double>> share;  // LAMMPS's breakdown, thermal-wall runs
};

// The machine is shared: a busy one slows MPI ranks that wait on each other far more than
// threads, so the load is printed beside the figures.
void print_load(const char* when) {
  std::ifstream in("/proc/loadavg");
  double one = 0, five = 0;
  in >> one >> five;
  std::printf("# load average %s: %.2f (1 min), %.2f (5 min)\n", when, one, five);
}

std::string make_temp_dir() {
  std::string path = (std::filesystem::temp_directory_path() / "shaker-peer-XXXXXX").string();
  if (!mkdtemp(path.data())) throw std::runtime_error("cannot create a directory in " + path);
  return path;
}

}  // namespace

static int run(int argc, char** argv) {
  CLI::App app{"shaker-bench-peer: shaker against LAMMPS on the paper's scene", "shaker-bench-peer"};
  BenchFlags flags;
  flags.takes = {.n0 = BenchFlags::absent};
  flags.threads = {1, 2};
  flags.threads_help = "shaker threads, and LAMMPS MPI ranks";
  int wall_every = 10;
  std::string work_dir;
  flags.takes.contact = true;  // LAMMPS gets the same law, time step and neighbor skin
  flags.add_to(app);
  bool fresh_start = false;
  app.add_flag("--fresh-start", fresh_start,
               "start from a fresh run's lattice (disks apart, T = 1) instead of the relaxed steady state");
  app.add_option("--wall-every", wall_every, "steps between LAMMPS's thermal-wall callbacks")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  app.add_option("--workdir", work_dir, "directory for the LAMMPS data files and logs (default: a temporary one)");
  if (const auto status = parse_bench_flags(app, flags, argc, argv)) return *status;
  PaperScene scene;
  scene.tc = flags.tc, scene.steps_per_contact = flags.steps_per_contact, scene.skin = flags.skin;
  const std::vector<int>& threads = flags.threads;
  const int repeat = flags.repeat;
  const double particle_steps = flags.particle_steps, t_relax = flags.t_relax;
  const std::string& json = flags.json;

  if (!lammps_available()) {
    const char* why = "lmp or mpirun not on PATH, peer comparison skipped";
    std::printf("# shaker-bench-peer: %s\n", why);
    write_report(json, "peer", {{"skipped", why}}, nlohmann::json::array());  // says so in the report
    return 0;
  }
  print_build_line("shaker-bench-peer");
  const GranHooke law = gran_hooke(calibrated_law(scene.contact()));
  const bool temporary = work_dir.empty();
  if (temporary) work_dir = make_temp_dir();
  std::filesystem::create_directories(work_dir);
  std::printf("# t_c %g, %g steps per contact (dt %g), skin %g, from %s\n", scene.tc, scene.steps_per_contact,
              scene.dt(), scene.skin, fresh_start ? "a fresh start" : "the relaxed steady state");
  std::printf("# LAMMPS: gran/hooke kn = %.10g, gamma_n = %.10g, limit_damping; thermal-wall callback every %d "
              "steps; files in %s\n",
              law.kn, law.gamma_n, wall_every, work_dir.c_str());
  print_load("before");
  std::printf("%8s %7s %12s %12s %12s %7s %6s %6s %6s %7s %6s\n", "N", "thr/rk", "shaker", "LAMMPS", "LAMMPS-el",
              "ratio", "Pair%", "Neigh%", "Comm%", "Modify%", "Other%");

  nlohmann::json results = nlohmann::json::array();
  std::string lammps_version;
  for (const std::size_t n : flags.n) {
    const Particles start =
        fresh_start ? initial_state({n, 1.0, scene.seed}, scene.box(n)) : steady_state(scene, n, t_relax, flags.cache);
    const std::string data = (std::filesystem::path(work_dir) / ("peer-n" + std::to_string(n) + ".data")).string();
    write_lammps_data(data, start, scene.box(n));
    const auto steps = std::max<std::uint64_t>(100, static_cast<std::uint64_t>(particle_steps / n));
    LammpsJob job{data, work_dir, "", law, scene.dt(), scene.skin, scene.ly, steps};
    std::map<int, Cell> cells;
    for (int r = 0; r < repeat; ++r)
      for (const int t : threads) {
        Cell& c = cells[t];
        c.shaker.push_back(shaker_rate(scene, start, t, steps));
        job.ranks = t;
        job.thermal_every = wall_every;
        job.tag = "n" + std::to_string(n) + "-np" + std::to_string(t) + "-thermal";
        const LammpsTiming thermal = run_lammps(job);
        job.thermal_every = 0;
        job.tag = "n" + std::to_string(n) + "-np" + std::to_string(t) + "-elastic";
        const LammpsTiming elastic = run_lammps(job);
        c.lammps.push_back(thermal.particle_steps_per_s());
        c.lammps_elastic.push_back(elastic.particle_steps_per_s());
        c.ratio.push_back(c.shaker.back() / c.lammps.back());
        for (const auto& [name, pct] : thermal.share) c.share[name].push_back(pct);
        lammps_version = thermal.version;
      }
    for (const int t : threads) {
      Cell& c = cells[t];
      auto share = [&](const char* name) { return median(c.share[name]); };
      std::printf("%8zu %7d %12.4g %12.4g %12.4g %7.1f %6.1f %6.1f %6.1f %7.1f %6.1f\n", n, t, median(c.shaker),
                  median(c.lammps), median(c.lammps_elastic), median(c.ratio), share("Pair"), share("Neigh"),
                  share("Comm"), share("Modify"), share("Other"));
      nlohmann::json row{{"n", n},
                         {"threads", t},
                         {"shaker_particle_steps_per_s", median(c.shaker)},
                         {"lammps_particle_steps_per_s", median(c.lammps)},
                         {"lammps_elastic_particle_steps_per_s", median(c.lammps_elastic)},
                         {"ratio", median(c.ratio)},
                         {"steps", steps},
                         {"repeats", repeat}};
      for (const auto& [name, v] : c.share) row["lammps_" + name + "_share"] = median(v) / 100;
      results.push_back(row);
    }
    std::fflush(stdout);
  }
  print_load("after");
  write_report(json, "peer",
               {{"n0", scene.n0}, {"q", scene.q}, {"ly", scene.ly}, {"tc", scene.tc},
                {"steps_per_contact", scene.steps_per_contact}, {"skin", scene.skin}, {"t_relax", t_relax},
                {"particle_steps", particle_steps}, {"fresh_start", fresh_start}, {"lammps_version", lammps_version},
                {"lammps_kn", law.kn}, {"lammps_gamma_n", law.gamma_n}, {"thermal_wall_every", wall_every}},
               results);
  if (temporary) std::filesystem::remove_all(work_dir);
  return 0;
}

int main(int argc, char** argv) {
  return shaker::bench::run_benchmark("shaker-bench-peer", [&] { return run(argc, argv); });
}
