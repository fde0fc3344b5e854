#pragma once
// Everything a scene of the vibrated box does besides declaring its flags and observers:
// claim the output, limit the threads, pick the engine and its compiled wall rule and
// body force from the flags, start fresh or continue a stopped run, record the scene, run
// to t_end and report. A scene's main.cpp is then its flags, its observers and one call:
//
//   return scene_main("shaker-x", "what it shows", argc, argv, declare_flags,
//                     [&](const SceneOptions& o, const std::string& config) {
//                       return run_box_scene("shaker-x", o, config, observers, gravity);
//                     });
#include <CLI/CLI.hpp>
#include <tbb/global_control.h>
#include <tbb/info.h>

#include <cstdio>
#include <exception>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <type_traits>
#include <vector>

#include "output_flags.hpp"
#include "divided_run.hpp"
#include "ranks.hpp"
#include "run_to_end.hpp"
#include "scene_options.hpp"
#include "dem_box.hpp"
#include "scene_record.hpp"
#include "shaker/dem/dem_engine.hpp"
#include "shaker/ed/ed_engine.hpp"
#include "shaker/init/initial_state.hpp"
#include "shaker/io/checkpoint.hpp"
#include "shaker/io/run_files.hpp"
#include "shaker/walls/wall_rule_registry.hpp"

namespace shaker {

// A stopped run's output, cut back to its checkpoint, with the observers' state loaded.
// Refuses a checkpoint and an output of two different runs.
template <class Observers>
std::unique_ptr<RunOutput> reopen_stopped_run(const RunFiles& files, const LoadedCheckpoint& saved,
                                              Observers& observers) {
  auto out = RunOutput::resume(files.out());
  h5::Handle root = h5::group(saved.file.id(), "/");
  const std::string saved_id =
      h5::has_attribute(root.get(), "run_id") ? h5::read_string_attribute(root.get(), "run_id") : std::string();
  if (saved_id != out->run_id())
    throw std::invalid_argument("--resume: " + files.checkpoint() + " (run " + saved_id + ") and " + files.partial() +
                                " (run " + out->run_id() + ") belong to different runs");
  out->truncate(saved.output_rows);
  load_observers(saved.file.id(), observers, *out);
  return out;
}

// The engine of a fresh run (from `fresh()`) or of a stopped one (from `saved(state)`), and
// the run's output, handed to `use(engine, output)`.
template <class Engine, class Observers, class Fresh, class Saved, class Use>
auto start_engine(const std::string& program, const SceneOptions& o, const std::string& config,
                  Observers& observers, const RunFiles& files, Fresh&& fresh, Saved&& saved,
                  const std::function<void(RunOutput&, const Engine&)>& record, Use&& use) {
  std::unique_ptr<RunOutput> out;
  std::unique_ptr<Engine> engine;
  if (o.resume) {
    const LoadedCheckpoint checkpoint = read_checkpoint(files.checkpoint());
    out = reopen_stopped_run(files, checkpoint, observers);
    h5::Handle state = h5::group(checkpoint.file.id(), "/engine");
    try {
      engine = saved(state.get());
    } catch (const std::invalid_argument& e) {  // the engine refuses what its law would not have saved
      throw std::invalid_argument(files.checkpoint() + ": " + e.what());
    }
  } else {
    // The engine first: a start it refuses (a bad --initial-state) leaves no output begun.
    engine = fresh();
    out = std::make_unique<RunOutput>(files.out(), RunFiles::new_run_id());
  }
  record_scene(*out, program, o, config);
  if (record) record(*out, *engine);
  return use(std::move(engine), std::move(out));
}

// `starting()`, where given, is called just before the engine is made (the files checked).
template <class Box, BodyForceField BodyForce, class Observers, class Use>
auto start_dem_engine(const std::string& program, const SceneOptions& o, const std::string& config,
                      Observers& observers, const RunFiles& files, const Box& box, BodyForce body_force, Use&& use,
                      const std::function<void()>& starting = {}) {
  constexpr PairNeeds needs = pair_needs_of<Observers>;
  using Engine = typename Box::template Engine<needs, BodyForce>;
  using Law = typename Box::ContactLawType;
  if (box.calibration.warning)
    std::fprintf(stderr, "%s: warning: %s\n", program.c_str(), box.calibration.warning->c_str());
  return start_engine<Engine>(
      program, o, config, observers, files,
      [&] {
        Particles initial = o.initial_particles();
        if (starting) starting();
        return std::make_unique<Engine>(box.template engine<needs>(std::move(initial), body_force));
      },
      [&](hid_t state) {
        DemState saved = read_dem_state(state, box.settings);
        if (starting) starting();
        return std::make_unique<Engine>(box.template engine<needs>(std::move(saved), body_force));
      },
      [&](RunOutput& out, const Engine&) {
        record_contact_law(out, Law::name, box.calibration.law.parameters(), box.calibration.restitution,
                           box.contact);
      },
      use);
}

// The flat engine, or the falling one when the scene has gravity.
template <class Observers, class Use>
auto start_ed_engine(const std::string& program, const SceneOptions& o, const std::string& config,
                     Observers& observers, const RunFiles& files, const std::optional<UniformGravity>& gravity,
                     Use&& use) {
  const EdSettings settings{.box = o.box(),
                            .restitution = o.contact().restitution,
                            .tc_time = o.tc_model_time,
                            .bottom_rule = make_wall_rule(o.bottom_wall, o.bottom_wall_parameters()),
                            .gravity = gravity.value_or(UniformGravity{})};
  auto start = [&]<class Engine>(std::type_identity<Engine>) {
    return start_engine<Engine>(
        program, o, config, observers, files,
        [&] { return std::make_unique<Engine>(settings, o.initial_particles()); },
        [&](hid_t state) { return std::make_unique<Engine>(settings, read_ed_state(state, settings)); }, {}, use);
  };
  return gravity ? start(std::type_identity<FallingEdEngine>{}) : start(std::type_identity<EdEngine>{});
}

// use(engine, output) with the engine of `o` (either engine, the bottom wall
// `o.bottom_wall`, and gravity when given), fresh or continuing the stopped run on the
// claimed `files`, and the run's output; `observers` are loaded from a stopped run's
// checkpoint. `use` is instantiated for every engine the flags can choose.
template <class Observers, class Use>
auto start_box_engine(const std::string& program, const SceneOptions& o, const std::string& config,
                      Observers& observers, const RunFiles& files, const std::optional<UniformGravity>& gravity,
                      Use&& use) {
  if (o.engine == "ed") return start_ed_engine(program, o, config, observers, files, gravity, use);
  return with_dem_box(o, [&](const auto& box) {
    return gravity ? start_dem_engine(program, o, config, observers, files, box, *gravity, use)
                   : start_dem_engine(program, o, config, observers, files, box, NoBodyForce{}, use);
  });
}

// The soft-disk box of `o` divided over the ranks of an MPI launch (divided_run.hpp): the
// lead claims the files and runs the scene; every rank steps its share of the disks.
// Each rank's threads are its share of its node's cores where --threads is left out.
template <class Observers>
int run_divided_box_scene(const std::string& program, const SceneOptions& o, const std::string& config,
                          Observers& observers, const std::optional<UniformGravity>& gravity, Ranks& ranks) {
  if (o.engine == "ed")
    throw std::invalid_argument(
        "--engine ed steps one system in one process: under mpirun, run an ensemble of it (--ensemble K), or run "
        "it without mpirun");
  std::optional<RunFiles> files;
  std::string error;
  if (ranks.lead()) {
    try {
      files.emplace(RunFiles::claim(o.out, o.resume, o.overwrite));
    } catch (const std::exception& e) {
      error = e.what();
    }
  }
  // Every rank hears whether the lead may go on; only the lead says why not.
  error = ranks.share_error(error);
  if (!error.empty()) {
    if (ranks.lead()) throw std::invalid_argument(error);
    return 0;  // the lead says why, and ends with the status (scene_main)
  }
  const int threads = o.threads > 0 ? o.threads : ranks.cores();
  tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
  return with_dem_box(
      o,
      [&](const auto& box) {
        auto run = [&](auto body_force) {
          if (ranks.lead()) {
            RankLead<typename std::decay_t<decltype(box)>::template Engine<pair_needs_of<Observers>,
                                                                           decltype(body_force)>>
                lead(ranks);
            return start_dem_engine(
                program, o, config, observers, *files, box, body_force,
                [&](auto engine, auto out) {
                  lead.attach(*engine);
                  {
                    h5::Handle parameters = out->group("/parameters");
                    h5::set_attribute(parameters.get(), "ranks", static_cast<std::int64_t>(ranks.size()));
                  }
                  const int code = run_to_end(program, o, config, lead, observers, *out, *files);
                  lead.finish();
                  return code;
                },
                [&] { lead.starting(); });
          }
          // The followers make their engines when the lead makes its own (the fresh start's
          // first list build is collective), or not at all if it fails before.
          if (!ranks.share_error("").empty()) return 0;  // the lead failed, and says why
          constexpr PairNeeds needs = pair_needs_of<Observers>;
          // A follower reads the stopped run's state itself (the lead has checked the files).
          // What stops a follower that the lead has not seen stop ends the whole job.
          try {
            auto make = [&] {
              if (!o.resume) return box.template engine<needs>(o.initial_particles(), body_force);
              const LoadedCheckpoint saved = read_checkpoint(checkpoint_path_for(RunFiles::resolve(o.out)));
              h5::Handle state = h5::group(saved.file.id(), "/engine");
              return box.template engine<needs>(read_dem_state(state.get(), box.settings), body_force);
            };
            auto engine = make();
            return follow_lead(engine, ranks);
          } catch (const std::exception& e) {
            Ranks::restore_follower_output();
            std::fprintf(stderr, "%s: error: rank %d: %s\n", program.c_str(), ranks.rank(), e.what());
            ranks.abort(1);
          }
        };
        return gravity ? run(*gravity) : run(NoBodyForce{});
      },
      ranks.transport());
}

// The box of `o` with `observers`, run to its end. Claims the output and limits the
// threads first. Under an MPI launcher the soft-disk engine's system is divided over the
// ranks (run_divided_box_scene).
template <class Observers>
int run_box_scene(const std::string& program, const SceneOptions& o, const std::string& config, Observers observers,
                  const std::optional<UniformGravity>& gravity = std::nullopt) {
  // Before any file exists: a signal that comes once the .partial is there is a stop (with
  // a checkpoint), never the default action.
  if (o.check) {
    if (!o.initial_state_file.empty()) (void)o.initial_particles();  // its disks checked too
    print_checked(program, std::to_string(o.particle_count()) + " disks in " + format_number(o.lx) + " x " +
                               format_number(o.ly) + ", engine " + o.engine + ", to t = " + format_number(o.t_end));
    return 0;
  }
  install_stop_handlers();
  std::optional<Ranks> ranks;
  if (Ranks::launched()) {
    int argc = 0;
    char** argv = nullptr;
    ranks.emplace(argc, argv);
    if (ranks->size() > 1) return run_divided_box_scene(program, o, config, observers, gravity, *ranks);
  }
  const RunFiles files = RunFiles::claim(o.out, o.resume, o.overwrite);
  const int threads = o.threads > 0 ? o.threads : tbb::info::default_concurrency();
  tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
  return start_box_engine(program, o, config, observers, files, gravity, [&](auto engine, auto out) {
    return run_to_end(program, o, config, *engine, observers, *out, files);
  });
}

// Parses the shared flags and the scene's own (`declare`), and --preset where the scene
// has presets (the first is the default), validates the shared ones and runs `body`; any
// error is one `program: error: ...` line and exit status 1.
// What a scene declares on each of its parses: its name and description, the shared flags
// into `o`, --preset where it has presets (the first the default, set on `o` here) and its
// own flags.
inline std::function<void(CLI::App&)> scene_declaration(const std::string& program, const std::string& description,
                                                        SceneOptions& o,
                                                        const std::function<void(CLI::App&)>& declare_own,
                                                        const std::vector<ScenePreset>& presets) {
  if (!presets.empty()) o.preset = presets.front().name;
  std::vector<std::string> names;
  for (const ScenePreset& p : presets) names.push_back(p.name);
  return [=, &o](CLI::App& app) {
    app.description(description);
    app.name(program);
    add_scene_options(app, o);
    if (!presets.empty())
      app.add_option("--preset", o.preset, describe_presets(presets))->check(CLI::IsMember(names))->capture_default_str();
    declare_own(app);
  };
}

inline int scene_main(const std::string& program, const std::string& description, int argc, char** argv,
                      const std::function<void(CLI::App&)>& declare_own,
                      const std::function<int(const SceneOptions&, const std::string&)>& body,
                      const std::vector<ScenePreset>& presets = {}) {
  Ranks::hold_back_follower_output();
  SceneOptions o;
  const auto declare = scene_declaration(program, description, o, declare_own, presets);
  std::string config;
  // Under an MPI launcher every rank refuses the same command, and the lead says why and
  // ends with the status: a follower ends with 0, since a follower that ended first with a
  // failure would have the launcher end the lead before it has said why.
  const bool follower = Ranks::launched_follower();
  if (auto code = parse_scene_options(declare, argc, argv, o, config, presets)) return follower ? 0 : *code;
  try {
    validate(o);
    return body(o, config);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: error: %s\n", program.c_str(), e.what());
    return follower ? 0 : 1;
  }
}

}  // namespace shaker
