#include "phase_scene.hpp"

#include <cmath>
#include <optional>
#include <stdexcept>
#include <tuple>

#include "common/box_effects.hpp"
#include "common/box_scene.hpp"
#include "ensemble.hpp"
#include "phase_flags.hpp"
#include "shaker/observe/phase_observer.hpp"

namespace shaker {

namespace {

struct PhaseFlags {
  PhaseSettings phases;
  BoxEffects effects;
  EnsembleSettings ensemble{.figures = {"nucleation time", "bubbles", "dense regions", "bubble density",
                                        "dense density", "bubble edge speed", "front speed",
                                        "size oscillation period", "size oscillation damping time"},
                             .member = {},
                             .merge = false};
};

void declare(CLI::App& app, PhaseFlags& f) {
  declare_phase_flags(app, f.phases);
  f.effects.declare(app);
  app.add_option("--ensemble", f.ensemble.members,
                 "run this many seeds (--seed, --seed + 1, ...), each to <out stem>-seed<S>.h5, and write the "
                 "distribution of their figures to --out; the same command again continues a stopped ensemble")
      ->capture_default_str();
  app.add_option("--jobs", f.ensemble.jobs,
                 "ensemble members at a time, shared over the ranks of an MPI launch (0: the cores, each rank its "
                 "share of its node's)")->capture_default_str();
  app.add_option("--member", f.ensemble.member,
                 "run member I (0 to --ensemble - 1) of the ensemble alone, as the ensemble would (seed --seed + I, "
                 "its own file), or `slurm`: I from SLURM_ARRAY_TASK_ID; for the tasks of a job array");
  app.add_flag("--merge", f.ensemble.merge,
               "write the ensemble's file from its completed members (run with --member), running none");
  app.parse_complete_callback([&app, &f] {
    if (f.ensemble.members != 0 && app.get_option("--resume")->count() > 0)
      throw CLI::ValidationError("--resume: an ensemble continues its stopped members when the same command runs "
                                 "again, without --resume");
    if (f.ensemble.members == 0 && (app.get_option("--member")->count() > 0 || f.ensemble.merge))
      throw CLI::ValidationError(std::string(f.ensemble.merge ? "--merge" : "--member") +
                                 " needs --ensemble K, the ensemble's number of members");
  });
}

void check(const PhaseFlags& f, const SceneOptions& o) {
  check_phase_flags(f.phases, o.lx);
  f.effects.checked(o);
  require(f.ensemble.members >= 0, "--ensemble " + std::to_string(f.ensemble.members) + " is negative");
  require(f.ensemble.jobs >= 0, "--jobs " + std::to_string(f.ensemble.jobs) + " is negative");
}

}  // namespace

ScenePreset fast_preset(const std::string& description, std::vector<std::string> flags) {
  flags.insert(flags.end(), {"ly=30", "q=0.05", "tc=0.04", "t-equil=100", "rho-every=20", "rho-bin=4", "phase-bin=8",
                             "phase-smooth-x=24", "phase-smooth-t=100", "phase-window=1000", "phase-persistence=500",
                             "phase-min-width=40", "phase-threshold=0.132", "snapshot-every=1000"});
  return {"fast", description, std::move(flags)};
}

ScenePreset paper_preset(const std::string& description, double maxwell_density, std::vector<std::string> flags) {
  flags.insert(flags.end(), {"lx=10240", "ly=100", "t-end=100000", "t-equil=1000", "rho-every=100", "rho-bin=10",
                             "phase-bin=10", "phase-smooth-x=50", "phase-smooth-t=500", "phase-window=10000",
                             "phase-persistence=2000", "phase-min-width=100", "snapshot-every=10000",
                             "phase-threshold=" + format_number(maxwell_density)});
  return {"paper", description, std::move(flags)};
}

ScenePreset paper_count_preset(const std::string& description, double maxwell_density, std::size_t count,
                               std::vector<std::string> flags) {
  ScenePreset preset = paper_preset(description, maxwell_density, std::move(flags));
  std::erase_if(preset.flags, [](const std::string& line) { return line.starts_with("lx="); });
  preset.held_count = count;
  return preset;
}

int phase_scene_main(const std::string& program, const std::string& description,
                     const std::vector<ScenePreset>& presets, int argc, char** argv) {
  hold_back_follower_refusals(argc, argv);
  PhaseFlags f;
  return scene_main(
      program, description, argc, argv, [&](CLI::App& app) { declare(app, f); },
      [&](const SceneOptions& o, const std::string& config) {
        check(f, o);
        if (f.ensemble.members != 0) return run_ensemble(program, o, config, argc, argv, f.ensemble);
        const PhaseSettings& phases = f.phases;
        return run_box_scene(program, o, config, box_observers(o, f.effects, PhaseObserver{phases}),
                             f.effects.checked(o));
      },
      presets);
}

}  // namespace shaker
