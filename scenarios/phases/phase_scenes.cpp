// What a phase scene is: its flags beside the shared ones, and each scene's presets.
#include <stdexcept>

#include "phase_flags.hpp"
#include "phase_scene.hpp"

namespace shaker {

void declare_phase_scene_flags(CLI::App& app, PhaseFlags& f) {
  declare_phase_flags(app, f.phases);
  f.effects.declare(app);
  app.add_option("--ensemble", f.ensemble.members,
                 "run this many seeds (--seed, --seed + 1, ...), each to <out stem>-seed<S>.h5, and write the "
                 "distribution of their figures to --out; the same command again continues a stopped ensemble")
      ->capture_default_str();
  app.add_option("--jobs", f.ensemble.jobs,
                 "ensemble members at a time, shared over the ranks of an MPI launch (0: the cores, each rank its "
                 "share of its node's)")
      ->capture_default_str();
  app.add_option("--member", f.ensemble.member,
                 "run member I (0 to --ensemble - 1) of the ensemble alone, as the ensemble would (seed --seed + I, "
                 "its own file), or `slurm`: I from SLURM_ARRAY_TASK_ID; for the tasks of a job array");
  app.add_flag("--merge", f.ensemble.merge,
               "write the ensemble's file from its completed members (run with --member), running none");
  app.parse_complete_callback([&app, &f] {
    if (f.ensemble.members != 0 && app.get_option("--resume")->count() > 0)
      throw CLI::ValidationError(
          "--resume: an ensemble continues its stopped members when the same command runs "
          "again, without --resume");
    if (f.ensemble.members == 0 && (app.get_option("--member")->count() > 0 || f.ensemble.merge))
      throw CLI::ValidationError(std::string(f.ensemble.merge ? "--merge" : "--member") +
                                 " needs --ensemble K, the ensemble's number of members");
  });
}

void check_phase_scene(const PhaseFlags& f, const SceneOptions& o) {
  check_phase_flags(f.phases, o.lx);
  f.effects.checked(o);
  require(f.ensemble.members >= 0, "--ensemble " + std::to_string(f.ensemble.members) + " is negative");
  require(f.ensemble.jobs >= 0, "--jobs " + std::to_string(f.ensemble.jobs) + " is negative");
}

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

const PhaseScene& phase_scene(const std::string& name) {
  static const PhaseScene bubble{
      "shaker-bubble",
      "shaker-bubble: a bubble nucleates in a metastable vibrated granular gas and oscillates "
      "(Argentina, Clerc & Soto, PRL 89, 044301, Figs. 2-3)",
      {
          fast_preset(
              "N = 14040, Lx = 1800, Ly = 30, n0 = 0.26, q = 0.05, to t = 4000: as far above its upper spinodal as the "
              "paper's run (docs/scenes.md)",
              {"n0=0.26", "lx=1800", "t-end=4000"}),
          paper_preset("the paper's run: N = 153600, Lx = 10240, Ly = 100, n0 = 0.15, q = 0.02, to t = 1e5", 0.0743,
                       {"n0=0.15", "q=0.02"}),
      }};
  static const PhaseScene coarsening{
      "shaker-coarsening",
      "shaker-coarsening: spinodal decomposition of a vibrated granular gas into bubbles that "
      "merge and coarsen (Argentina, Clerc & Soto, PRL 89, 044301, Fig. 4)",
      {
          fast_preset("N = 9000, Lx = 2000, Ly = 30, n0 = 0.15, q = 0.05, to t = 4000: inside its spinodal band "
                      "(docs/scenes.md)",
                      {"n0=0.15", "lx=2000", "t-end=4000"}),
          paper_preset("the paper's run: N = 153600, Lx = 10240, Ly = 100, n0 = 0.15, q = 0.01, to t = 1e5", 0.0963,
                       {"n0=0.15", "q=0.01"}),
      }};
  static const PhaseScene dense_nucleation{
      "shaker-dense-nucleation",
      "shaker-dense-nucleation: dense regions nucleate in a dilute metastable vibrated granular "
      "gas (the low-density side of Argentina, Clerc & Soto, PRL 89, 044301)",
      {
          fast_preset("N = 9840, Lx = 4000, Ly = 30, n0 = 0.082, q = 0.05, to t = 6000: just below its lower spinodal "
                      "(docs/scenes.md)",
                      {"n0=0.082", "lx=4000", "t-end=6000"}),
          paper_count_preset("the paper's protocol: N = 153600 and Ly = 100 at q = 0.02, the density lowered (Lx = N / "
                             "(n0 Ly): 51200 at the preset's n0 = 0.03, in the dilute metastable band as far below the "
                             "lower spinodal as the paper's bubble run is above the upper one), to t = 1e5",
                             0.0743, 153600, {"n0=0.03", "q=0.02"}),
      }};
  static const PhaseScene tilted{
      "shaker-tilted",
      "shaker-tilted: the phase separation of a vibrated granular gas on an inclined table "
      "(gravity along -y, towards the thermal wall, or along x)",
      {
          fast_preset("the fast coarsening box tilted towards its thermal wall: gravity 1e-3 along -y, m g Ly = 0.03 "
                      "T_wall",
                      {"n0=0.15", "lx=2000", "gravity=[0,-1e-3]", "t-end=4000"}),
          paper_preset("the paper's Fig. 4 box tilted towards its thermal wall: gravity 3e-4 along -y, m g Ly = 0.03 "
                       "T_wall",
                       0.0963, {"n0=0.15", "q=0.01", "gravity=[0,-3e-4]"}),
      }};
  if (name == "bubble") return bubble;
  if (name == "coarsening") return coarsening;
  if (name == "dense-nucleation") return dense_nucleation;
  if (name == "tilted") return tilted;
  throw std::invalid_argument("scene " + name + " is not a phase scene (bubble, coarsening, dense-nucleation, tilted)");
}

}  // namespace shaker
