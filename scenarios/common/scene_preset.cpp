#include "scene_preset.hpp"

#include <stdexcept>

namespace shaker {

const ScenePreset& find_preset(const std::vector<ScenePreset>& presets, const std::string& name) {
  std::string names;
  for (const ScenePreset& p : presets) {
    if (p.name == name) return p;
    names += (names.empty() ? "" : ", ") + p.name;
  }
  throw std::invalid_argument("--preset " + name + " is not a preset (" + names + ")");
}

std::string describe_presets(const std::vector<ScenePreset>& presets) {
  std::string text =
      "the run to start from: its flags replace the defaults listed here, and any flag given overrides them:";
  for (const ScenePreset& p : presets) {
    text += "\n  " + p.name + ": " + p.description + "\n    ";
    for (const std::string& flag : p.flags) text += " --" + flag;
  }
  return text;
}

}  // namespace shaker
