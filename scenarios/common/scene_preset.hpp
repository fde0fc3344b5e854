#pragma once
// A scene's named runs: --preset NAME puts a set of flag values under the user's --config
// file and command line, so that one word gives the paper's run or a fast one and every
// flag still overrides it.
#include <cstddef>
#include <string>
#include <vector>

namespace shaker {

struct ScenePreset {
  std::string name;
  std::string description;         // one line, for --help
  std::vector<std::string> flags;  // "key=value" as in a --config file (keys are the long flags)
  // A protocol that keeps the number of disks at any density (the paper's dense
  // nucleation: N = 153600 and Ly = 100 as n0 is lowered): unless --lx is given, the box
  // is Lx = N / (n0 Ly) for the --n0 and --ly in effect; a --n given is the N held, at
  // the preset's n0. 0: the preset's --lx.
  std::size_t held_count = 0;
};

// The preset called `name`, or an invalid_argument naming the presets there are.
const ScenePreset& find_preset(const std::vector<ScenePreset>& presets, const std::string& name);

// The --help text of a --preset flag: each preset's name and description.
std::string describe_presets(const std::vector<ScenePreset>& presets);

}  // namespace shaker
