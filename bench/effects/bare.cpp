// shaker-bench-effects-bare: the effect-cost benchmark's bare scene (elastic walls, no
// gravity, no observers) in a program that contains no code of any optional effect: it
// instantiates no thermal wall, body force, observer or pair tally, so none is compiled in.
// shaker-bench-effects runs it beside its own bare scene to show that what a scene leaves
// out costs it nothing. Prints the particle-steps/s of one run from a saved state.
#include <CLI/CLI.hpp>
#include <tbb/global_control.h>

#include <cstdio>
#include <tuple>

#include "effects/timed_run.hpp"
#include "support/paper_scene.hpp"
#include "support/report.hpp"
#include "support/state_file.hpp"

using namespace shaker;
using namespace shaker::bench;

static int run(int argc, char** argv) {
  CLI::App app{"shaker-bench-effects-bare: the bare scene, built without any optional effect",
               "shaker-bench-effects-bare"};
  std::string start;
  std::uint64_t steps = 1000;
  int threads = 1;
  app.add_option("--start", start, "state file written by shaker-bench-effects")->required();
  app.add_option("--steps", steps, "steps to time")->capture_default_str();
  app.add_option("--threads", threads, "threads")->capture_default_str();
  CLI11_PARSE(app, argc, argv);
  tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);

  const PaperScene scene;
  const Particles p = load_state(start);
  using Elastic = Wall<SpecularRule>;
  DemEngine<LinearSpringDashpot, Elastic, Elastic, NoBodyForce, PairNeeds{}> e(
      scene.settings(p.size()), scene.law(), p, Elastic{.plane = WallPlane::bottom_of(scene.box(0)), .rule = {}},
      scene.elastic_top());
  std::printf("%.6g\n", timed_run(e, std::tuple<>{}, steps, {}));
  return 0;
}

int main(int argc, char** argv) {
  return shaker::bench::run_benchmark("shaker-bench-effects-bare", [&] { return run(argc, argv); });
}
