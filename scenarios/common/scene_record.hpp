#pragma once
// Writes what a run was asked to do into its output: every parameter, the derived contact
// coefficients and measured restitution of the scheme, seed, version and git commit.
#include <string>

#include "scene_options.hpp"
#include "shaker/io/run_output.hpp"
#include "shaker/sim/dem_engine.hpp"

namespace shaker {

void record_scene(RunOutput& out, const SceneOptions& o, const EngineSettings& settings, const ContactSpec& contact,
                  const std::string& config_text);

}  // namespace shaker
