#pragma once
// What the phase-separation scenes (bubble, coarsening, dense nucleation, tilted table)
// share: the box's observers plus the phase observer, its flags, particle snapshots and
// gravity. A scene is then its presets (each splitting the phases at the Maxwell density
// of its box's equation of state, docs/scenes.md) and one call:
//
//   int main(int argc, char** argv) {
//     return phase_scene_main("shaker-x", "what it shows", presets, argc, argv);
//   }
#include <string>
#include <vector>

#include "common/scene_preset.hpp"

namespace shaker {

int phase_scene_main(const std::string& program, const std::string& description,
                     const std::vector<ScenePreset>& presets, int argc, char** argv);

}  // namespace shaker
