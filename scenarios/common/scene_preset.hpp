#pragma once
// A scene's named runs: --preset NAME puts a set of flag values under the user's --config
// file and command line, so that one word gives the paper's run or a fast one and every
// flag still overrides it.
#include <string>
#include <vector>

namespace shaker {

struct ScenePreset {
  std::string name;
  std::string description;         // one line, for --help
  std::vector<std::string> flags;  // "key=value" as in a --config file (keys are the long flags)
};

// The preset called `name`, or an invalid_argument naming the presets there are.
const ScenePreset& find_preset(const std::vector<ScenePreset>& presets, const std::string& name);

// The --help text of a --preset flag: each preset's name and description.
std::string describe_presets(const std::vector<ScenePreset>& presets);

}  // namespace shaker
