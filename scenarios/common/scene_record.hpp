#pragma once
// Writes what a run was asked to do into its output: every parameter, the derived contact
// coefficients and measured restitution of the scheme, seed, version and git commit.
#include <string>
#include <string_view>

#include "scene_options.hpp"
#include "shaker/io/run_output.hpp"
#include "shaker/contact/contact_law.hpp"

namespace shaker {

// What every engine's run records; `program` is the executable that wrote it (shaker-box,
// shaker-bubble, ...), so that a file can be told from another program's.
void record_scene(RunOutput& out, const std::string& program, const SceneOptions& o, const std::string& config_text);
// The soft-disk contact law: its name, its parameters and the restitution of the scheme as
// integrated.
void record_contact_law(RunOutput& out, std::string_view law, const ContactParameters& parameters,
                        const PhaseStatistics& restitution, const ContactSpec& contact);

}  // namespace shaker
