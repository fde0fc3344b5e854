#include "phase_scene.hpp"

#include "common/box_effects.hpp"
#include "common/box_scene.hpp"
#include "ensemble.hpp"
#include "shaker/observe/phase_observer.hpp"

namespace shaker {

int phase_scene_main(const PhaseScene& scene, int argc, char** argv) {
  const std::string& program = scene.program;
  PhaseFlags f;
  return scene_main(
      program, scene.description, argc, argv, [&](CLI::App& app) { declare_phase_scene_flags(app, f); },
      [&](const SceneOptions& o, const std::string& config) {
        check_phase_scene(f, o);
        if (f.ensemble.members != 0) return run_ensemble(program, o, config, argc, argv, f.ensemble);
        const PhaseSettings& phases = f.phases;
        return run_box_scene(program, o, config, box_observers(o, f.effects, PhaseObserver{phases}),
                             f.effects.checked(o));
      },
      scene.presets);
}

}  // namespace shaker
