// shaker-bench-effects: what each optional effect costs. From the bare scene (the paper's
// box with both walls elastic, no observers) the effects of shaker-box's default scene are
// added one at a time, each a distinct engine type, until the row that is shaker-box
// itself; gravity is then added on top. A last row runs the bare scene in a separate
// program built without any effect's code (shaker-bench-effects-bare): its throughput
// equal to the first row's shows that an effect left out costs nothing. All rows run
// interleaved within each repeat, from one relaxed state; ratios are medians of
// per-repeat ratios.
#include <CLI/CLI.hpp>
#include <tbb/global_control.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <string>
#include <tuple>
#include <vector>

#include "effects/timed_run.hpp"
#include "shaker/observe/collisions.hpp"
#include "shaker/observe/density_field.hpp"
#include "shaker/observe/energy_balance.hpp"
#include "shaker/observe/pressure.hpp"
#include "shaker/observe/profiles.hpp"
#include "shaker/observe/temperature.hpp"
#include "support/bench_flags.hpp"
#include "support/paper_scene.hpp"
#include "support/report.hpp"
#include "support/state_file.hpp"

using namespace shaker;
using namespace shaker::bench;

namespace {

using Elastic = Wall<SpecularRule>;
using Thermal = Wall<ThermalRule>;
constexpr UniformGravity weak_gravity{0.0, -0.01};  // weak: the short run keeps the state

struct Setup {
  PaperScene scene;
  Particles start;
  std::uint64_t steps;
  std::filesystem::path scratch;
};

template <class Bottom, class Force, class... Obs>
double run_variant(const Setup& s, Bottom bottom, Force force, std::tuple<Obs...> observers) {
  constexpr PairNeeds needs = pair_needs_of<std::tuple<Obs...>>;
  DemEngine<LinearSpringDashpot, Bottom, Elastic, Force, needs> e(s.scene.settings(s.start.size()), s.scene.law(),
                                                                  s.start, bottom, s.scene.elastic_top(), force);
  return timed_run(e, observers, s.steps, s.scratch);
}

struct Variant {
  std::string name;
  std::function<double()> run;
};

// The rows, each adding one effect to the one before it.
std::vector<Variant> variants(const Setup& s) {
  const Elastic elastic{.plane = WallPlane::bottom_of(s.scene.box(0)), .rule = {}};
  const Thermal thermal = s.scene.thermal_bottom();
  const TemperatureObserver t;
  const PressureObserver p;
  const CollisionObserver c;
  const EnergyBalanceObserver e;
  const ProfileObserver pr;
  const DensityFieldObserver d;
  const NoBodyForce none;
  return {
      {"bare: both walls elastic", [=, &s] { return run_variant(s, elastic, none, std::tuple{}); }},
      {"+ thermal bottom wall", [=, &s] { return run_variant(s, thermal, none, std::tuple{}); }},
      {"+ temperature", [=, &s] { return run_variant(s, thermal, none, std::tuple{t}); }},
      {"+ pressure (virial)", [=, &s] { return run_variant(s, thermal, none, std::tuple{t, p}); }},
      {"+ collisions (contact flags)", [=, &s] { return run_variant(s, thermal, none, std::tuple{t, p, c}); }},
      {"+ energy balance (dissipation)",
       [=, &s] { return run_variant(s, thermal, none, std::tuple{t, p, c, e}); }},
      {"+ profiles", [=, &s] { return run_variant(s, thermal, none, std::tuple{t, p, c, e, pr}); }},
      {"+ density field (= shaker-box)",
       [=, &s] { return run_variant(s, thermal, none, std::tuple{t, p, c, e, pr, d}); }},
      {"+ gravity", [=, &s] { return run_variant(s, thermal, weak_gravity, std::tuple{t, p, c, e, pr, d}); }},
  };
}

// The bare scene in the program without effect code, run as a child process.
double run_without_effect_code(const Setup& s, const std::filesystem::path& state, int threads) {
  const auto exe = std::filesystem::canonical("/proc/self/exe").parent_path() / "shaker-bench-effects-bare";
  const std::string cmd = exe.string() + " --start " + state.string() + " --steps " + std::to_string(s.steps) +
                          " --threads " + std::to_string(threads);
  std::FILE* pipe = popen(cmd.c_str(), "r");
  double rate = 0;
  const bool read = pipe && std::fscanf(pipe, "%lf", &rate) == 1;
  if (!pipe || pclose(pipe) != 0 || !read) throw std::runtime_error("failed: " + cmd);
  return rate;
}

}  // namespace

static int run(int argc, char** argv) {
  CLI::App app{"shaker-bench-effects: the cost of each optional effect", "shaker-bench-effects"};
  BenchFlags flags;
  flags.takes = {.n = BenchFlags::one, .n0 = BenchFlags::absent, .threads = BenchFlags::one};
  flags.n = {15360};
  flags.particle_steps = 2e8;
  flags.repeat = 5;
  flags.add_to(app);
  if (const auto status = parse_bench_flags(app, flags, argc, argv)) return *status;
  const std::size_t n = flags.n.front();
  const int threads = flags.threads.front(), repeat = flags.repeat;
  tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);

  Setup s{PaperScene{}, {}, std::max<std::uint64_t>(100, std::uint64_t(flags.particle_steps / n)), {}};
  s.start = steady_state(s.scene, n, flags.t_relax, flags.cache);
  const auto dir = std::filesystem::temp_directory_path() / ("shaker-bench-effects-" + std::to_string(getpid()));
  std::filesystem::create_directories(dir);
  s.scratch = dir / "observers.h5";
  const auto state = dir / "start.h5";
  save_state(s.start, state);

  const std::vector<Variant> rows = variants(s);
  const std::size_t without_code = rows.size();  // the extra row
  std::vector<std::vector<double>> rate(rows.size() + 1), vs_bare(rows.size() + 1), vs_previous(rows.size() + 1);
  for (int r = 0; r < repeat; ++r) {
    std::vector<double> now(rows.size() + 1);
    for (std::size_t k = 0; k < rows.size(); ++k) now[k] = rows[k].run();
    now[without_code] = run_without_effect_code(s, state, threads);
    for (std::size_t k = 0; k <= rows.size(); ++k) {
      rate[k].push_back(now[k]);
      vs_bare[k].push_back(now[k] / now[0]);
      const std::size_t previous = k == without_code ? 0 : (k == 0 ? 0 : k - 1);
      vs_previous[k].push_back(now[previous] / now[k] - 1);  // extra time per step
    }
  }
  std::filesystem::remove_all(dir);

  print_build_line("shaker-bench-effects");
  std::printf("# N = %zu, %d thread(s), %llu steps per run, %d repeats\n", n, threads,
              static_cast<unsigned long long>(s.steps), repeat);
  std::printf("%-34s %12s %9s %17s %16s\n", "scene", "p-steps/s", "vs bare", "(range)", "step cost added");
  nlohmann::json results = nlohmann::json::array();
  for (std::size_t k = 0; k <= rows.size(); ++k) {
    const std::string name = k == without_code ? "bare, program without effect code" : rows[k].name;
    const double added = k == 0 ? 0 : 100 * median(vs_previous[k]);
    const auto [lo, hi] = std::minmax_element(vs_bare[k].begin(), vs_bare[k].end());
    std::printf("%-34s %12.4g %9.3f    [%5.3f, %5.3f] %15.1f%%\n", name.c_str(), median(rate[k]), median(vs_bare[k]),
                *lo, *hi, added);
    results.push_back({{"scene", name}, {"particle_steps_per_s", median(rate[k])},
                       {"throughput_vs_bare", median(vs_bare[k])},
                       {"step_cost_added", added / 100},
                       {"throughput_vs_bare_all", vs_bare[k]}});
  }
  std::printf("# vs bare: median over repeats of the throughput ratio to the bare row of the same repeat, and its range;\n"
              "# step cost added: time per step against the row above (the last row: against the bare row)\n");
  write_report(flags.json, "effects",
               {{"n", n}, {"threads", threads}, {"steps", s.steps}, {"repeats", repeat},
                {"gravity", weak_gravity.gy}},
               results);
  return 0;
}

int main(int argc, char** argv) {
  return shaker::bench::run_benchmark("shaker-bench-effects", [&] { return run(argc, argv); });
}
