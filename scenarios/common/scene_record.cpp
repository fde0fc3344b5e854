#include "scene_record.hpp"

#include <tbb/global_control.h>

#include "shaker/util/build_info.hpp"

namespace shaker {

void record_scene(RunOutput& out, const std::string& program, const SceneOptions& o, const std::string& config_text) {
  h5::Handle root = out.group("/");
  h5::set_attribute(root.get(), "program", program);
  h5::set_attribute(root.get(), "version", std::string(build_version()));
  h5::set_attribute(root.get(), "git_commit", std::string(build_commit()));
  h5::set_attribute(root.get(), "compiler", std::string(build_compiler()));
  h5::set_attribute(root.get(), "engine", o.engine);
  if (!o.preset.empty()) h5::set_attribute(root.get(), "preset", o.preset);
  // The exact flags as a config file: `--config` with this text reproduces the run.
  h5::set_attribute(root.get(), "config", config_text);

  h5::Handle p = out.group("/parameters");
  h5::set_attribute(p.get(), "n", static_cast<std::int64_t>(o.particle_count()));
  h5::set_attribute(p.get(), "n0", o.density());
  h5::set_attribute(p.get(), "lx", o.lx);
  h5::set_attribute(p.get(), "ly", o.ly);
  h5::set_attribute(p.get(), "q", o.q);
  h5::set_attribute(p.get(), "restitution", o.contact().restitution);
  h5::set_attribute(p.get(), "tc", o.tc);
  h5::set_attribute(p.get(), "steps_per_contact", o.steps_per_contact);
  h5::set_attribute(p.get(), "contact_law", o.contact_law);
  h5::set_attribute(p.get(), "dt", o.contact().time_step());
  h5::set_attribute(p.get(), "tc_model_time", o.tc_model_time);
  h5::set_attribute(p.get(), "wall_temperature", o.wall_temperature);
  h5::set_attribute(p.get(), "vibration_speed", o.vibration_speed);
  h5::set_attribute(p.get(), "vibration_frequency", o.vibration_frequency);
  h5::set_attribute(p.get(), "bottom_wall", o.bottom_wall);
  h5::set_attribute(p.get(), "t_end", o.t_end);
  h5::set_attribute(p.get(), "t_equil", o.t_equil);
  h5::set_attribute(p.get(), "sample_every", o.sample_every);
  h5::set_attribute(p.get(), "rho_every", o.rho_every);
  h5::set_attribute(p.get(), "skin", o.skin);
  h5::set_attribute(p.get(), "adapt_skin", static_cast<std::int64_t>(o.adapt_skin));
  h5::set_attribute(p.get(), "neighbor", o.neighbor);
  h5::set_attribute(p.get(), "seed", static_cast<std::int64_t>(o.seed));
  h5::set_attribute(p.get(), "threads",
                    static_cast<std::int64_t>(tbb::global_control::active_value(tbb::global_control::max_allowed_parallelism)));

  out.flush();
}

void record_contact_law(RunOutput& out, std::string_view law, const ContactParameters& parameters,
                        const PhaseStatistics& e, const ContactSpec& contact) {
  h5::Handle c = out.group("/contact");
  h5::set_attribute(c.get(), "law", std::string(law));
  for (const auto& [name, value] : parameters) h5::set_attribute(c.get(), name, value);
  h5::set_attribute(c.get(), "restitution_requested", contact.restitution);
  h5::set_attribute(c.get(), "restitution_scheme_mean", e.mean);
  h5::set_attribute(c.get(), "restitution_scheme_mean_square", e.mean_square);
  h5::set_attribute(c.get(), "restitution_scheme_min", e.min);
  h5::set_attribute(c.get(), "restitution_scheme_max", e.max);
  out.flush();
}

}  // namespace shaker
