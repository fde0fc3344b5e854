#pragma once
// What the phase-separation scenes (bubble, coarsening, dense nucleation, tilted table)
// share: the box's observers plus the phase observer, its flags, particle snapshots and
// gravity. A scene is then its presets (each splitting the phases at the Maxwell density
// of its box's equation of state, docs/scenes.md) and one call:
//
//   int main(int argc, char** argv) { return phase_scene_main(phase_scene("x"), argc, argv); }
#include <CLI/CLI.hpp>

#include <string>
#include <vector>

#include "common/box_effects.hpp"
#include "common/scene_options.hpp"
#include "common/scene_preset.hpp"
#include "ensemble.hpp"
#include "shaker/observe/phase_observer.hpp"

namespace shaker {

// The two boxes the presets run, with their sampling and phase detection; a preset adds
// its density, width, length of run and what else it changes.
//   fast: Ly = 30, q = 0.05, t_c = 0.04, rho(x) every 20 in bins of 4, particle snapshots
//         every 1000, phases split at 0.132, the Maxwell density of this box's equation
//         of state;
//   paper: Ly = 100, Lx = 10240, rho(x) every 100 in bins of 10, snapshots every 1e4,
//         phases split at
//         `maxwell_density` (of the paper's box at the preset's q: 0.0743 at q = 0.02,
//         0.0963 at q = 0.01).
ScenePreset fast_preset(const std::string& description, std::vector<std::string> flags);
ScenePreset paper_preset(const std::string& description, double maxwell_density, std::vector<std::string> flags);
// The paper's box at a fixed count of disks: Lx = count / (n0 Ly) at whatever --n0 is in
// effect (the paper's dense nucleation keeps N = 153600 and Ly = 100 as n0 is lowered).
ScenePreset paper_count_preset(const std::string& description, double maxwell_density, std::size_t count,
                               std::vector<std::string> flags);

// A phase scene: its program, its description (--help's first line) and its presets, the
// first the default.
struct PhaseScene {
  std::string program, description;
  std::vector<ScenePreset> presets;
};
// The scene `name` names: bubble, coarsening, dense-nucleation or tilted (phase_scenes.cpp);
// throws std::invalid_argument for another name.
const PhaseScene& phase_scene(const std::string& name);

// What the phase scenes take beside the shared flags: the phase observer's settings, the
// box's effects (gravity, snapshots) and an ensemble's.
struct PhaseFlags {
  PhaseSettings phases;
  BoxEffects effects;
  EnsembleSettings ensemble{.figures = {"nucleation time", "bubbles", "dense regions", "bubble density",
                                        "dense density", "bubble edge speed", "front speed",
                                        "size oscillation period", "size oscillation damping time"},
                             .member = {},
                             .merge = false};
};
// Declares them on `app`, with the checks CLI11 makes as it parses (--ensemble against
// --resume, --member and --merge).
void declare_phase_scene_flags(CLI::App& app, PhaseFlags& f);
// Throws std::invalid_argument naming the flag where the flags cannot run in the box of `o`.
void check_phase_scene(const PhaseFlags& f, const SceneOptions& o);

// The scene's command: its flags, then one run or an ensemble.
int phase_scene_main(const PhaseScene& scene, int argc, char** argv);

}  // namespace shaker
