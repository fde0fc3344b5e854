// shaker-box: the paper's vibrated box. Thermal bottom wall (or any registered rule:
// --bottom-wall), elastic top wall, periodic in x; optional gravity (the tilted-table generalisation). --engine dem (soft disks,
// default) or ed (the event-driven hard-disk reference), with the same observers and
// output. A tall narrow box measures
// the equation of state p_xx(n0); a wide one shows the phase separation in rho(x, t).
#include <CLI/CLI.hpp>
#include <tbb/global_control.h>
#include <tbb/info.h>

#include <cmath>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <memory>
#include <tuple>

#include "common/run_scene.hpp"
#include "common/scene_options.hpp"
#include "common/scene_record.hpp"
#include "shaker/ed/ed_engine.hpp"
#include "shaker/init/initial_state.hpp"
#include "shaker/io/checkpoint.hpp"
#include "shaker/io/run_files.hpp"
#include "shaker/observe/collisions.hpp"
#include "shaker/observe/density_field.hpp"
#include "shaker/observe/energy_balance.hpp"
#include "shaker/observe/pressure.hpp"
#include "shaker/observe/profiles.hpp"
#include "shaker/observe/snapshots.hpp"
#include "shaker/observe/temperature.hpp"
#include "shaker/dem/dem_engine.hpp"
#include "shaker/walls/wall_rule_registry.hpp"

using namespace shaker;

namespace {

struct BoxExtras {
  std::vector<double> gravity;  // empty: no gravity
  double snapshot_every = 0;
};

using Observers = std::tuple<TemperatureObserver, PressureObserver, CollisionObserver, EnergyBalanceObserver,
                             ProfileObserver, DensityFieldObserver, SnapshotObserver>;

Observers make_observers(const SceneOptions& o, const BoxExtras& extras) {
  return {TemperatureObserver{},         PressureObserver{},
          CollisionObserver{},           EnergyBalanceObserver{},
          ProfileObserver{o.profile_bin}, DensityFieldObserver{o.rho_bin},
          SnapshotObserver{extras.snapshot_every}};
}

// A stopped run's output, cut back to its checkpoint, with the observers' state loaded.
// Refuses a checkpoint and an output of two different runs.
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

// Runs `engine` to t_end with the box's observers, then reports: the summary (however the
// run ended) on stdout, what happened to the files on stderr.
template <class Engine>
int run_to_end(const SceneOptions& o, const std::string& config, Engine& engine, Observers& observers,
               RunOutput& out, const RunFiles& files) {
  install_stop_handlers();
  const RunResult r = run_scene(o, config, engine, observers, out, o.resume);
  r.summary.print(stdout);
  std::fflush(stdout);
  for (const std::string& w : r.warnings) std::fprintf(stderr, "shaker-box: warning: %s\n", w.c_str());
  switch (r.end) {
    case RunEnd::completed:
      std::filesystem::remove(files.checkpoint());
      std::printf("output: %s\n", files.out().c_str());
      return 0;
    case RunEnd::stopped:
      std::fprintf(stderr, "shaker-box: stopped at t = %g; continue with: shaker-box --out %s --resume\n",
                   engine.time(), o.out.c_str());
      return 130;
    case RunEnd::failed:
      break;
  }
  if (r.checkpoint_time >= 0) {
    std::fprintf(stderr, "shaker-box: error: %s (the checkpoint at t = %g is kept: shaker-box --out %s --resume)\n",
                 r.error.c_str(), r.checkpoint_time, o.out.c_str());
  } else {
    // Nothing to continue from: keep what was written for inspection, out of the way of a
    // new run.
    std::error_code ec;
    std::filesystem::rename(files.partial(), files.out() + ".failed", ec);
    std::fprintf(stderr, "shaker-box: error: %s (no checkpoint yet; what was written is in %s.failed)\n",
                 r.error.c_str(), files.out().c_str());
  }
  return 1;
}

template <WallRule BottomRule, BodyForceField BodyForce>
int run_dem(const SceneOptions& o, const BoxExtras& extras, const std::string& config, const RunFiles& files) {
  static constexpr PairNeeds needs = pair_needs_of<Observers>;
  using Bottom = Wall<BottomRule>;
  using Top = Wall<SpecularRule>;
  using Engine = DemEngine<LinearSpringDashpot, Bottom, Top, BodyForce, needs>;

  const ContactSpec contact = o.contact();
  const Calibration calibration = calibrate(contact);
  if (calibration.warning) std::fprintf(stderr, "shaker-box: warning: %s\n", calibration.warning->c_str());
  const DemSettings settings{.box = o.box(),
                             .dt = contact.time_step(),
                             .skin = o.skin,
                             .neighbor_method = o.neighbor_method(),
                             .reorder_every = o.reorder_every};
  const Bottom bottom{.plane = WallPlane::bottom_of(settings.box), .rule = BottomRule::from(o.bottom_wall_parameters())};
  const Top top{.plane = WallPlane::top_of(settings.box), .rule = {}};
  BodyForce body_force{};
  if constexpr (has_body_force<BodyForce>) body_force = {extras.gravity[0], extras.gravity[1]};
  Observers observers = make_observers(o, extras);

  std::unique_ptr<RunOutput> out;
  std::unique_ptr<Engine> engine;
  if (o.resume) {
    const LoadedCheckpoint saved = read_checkpoint(files.checkpoint());
    out = reopen_stopped_run(files, saved, observers);
    h5::Handle state = h5::group(saved.file.id(), "/engine");
    engine = std::make_unique<Engine>(settings, calibration.law, read_dem_state(state.get(), settings), bottom, top,
                                      body_force);
  } else {
    out = std::make_unique<RunOutput>(files.out(), RunFiles::new_run_id());
    engine = std::make_unique<Engine>(settings, calibration.law,
                                      initial_state({o.particle_count(), o.initial_temperature, o.seed}, o.box()),
                                      bottom, top, body_force);
  }
  record_scene(*out, o, config);
  record_contact_law(*out, engine->law(), settings.dt, contact);
  return run_to_end(o, config, *engine, observers, *out, files);
}

int run_ed(const SceneOptions& o, const BoxExtras& extras, const std::string& config, const RunFiles& files) {
  const EdSettings settings{.box = o.box(),
                            .restitution = o.contact().restitution,
                            .tc_time = o.tc_model_time,
                            .bottom_rule = make_wall_rule(o.bottom_wall, o.bottom_wall_parameters())};
  Observers observers = make_observers(o, extras);
  std::unique_ptr<RunOutput> out;
  std::unique_ptr<EdEngine> engine;
  if (o.resume) {
    const LoadedCheckpoint saved = read_checkpoint(files.checkpoint());
    out = reopen_stopped_run(files, saved, observers);
    h5::Handle state = h5::group(saved.file.id(), "/engine");
    engine = std::make_unique<EdEngine>(settings, read_ed_state(state.get(), settings));
  } else {
    out = std::make_unique<RunOutput>(files.out(), RunFiles::new_run_id());
    engine = std::make_unique<EdEngine>(settings,
                                        initial_state({o.particle_count(), o.initial_temperature, o.seed}, o.box()));
  }
  record_scene(*out, o, config);
  return run_to_end(o, config, *engine, observers, *out, files);
}

}  // namespace

int main(int argc, char** argv) {
  SceneOptions o;
  BoxExtras extras;
  auto declare = [&](CLI::App& app) {
    app.description("shaker-box: vibrated granular gas in a box (Argentina, Clerc & Soto, PRL 89, 044301)");
    app.name("shaker-box");
    add_scene_options(app, o);
    app.add_option("--gravity", extras.gravity, "uniform gravity gx gy (default: none)")->expected(2);
    app.add_option("--snapshot-every", extras.snapshot_every, "interval of particle snapshots (0: none)")
        ->capture_default_str();
  };
  std::string config;
  if (auto code = parse_scene_options(declare, argc, argv, o, config)) return *code;
  try {
    validate(o);
    for (const double g : extras.gravity)
      if (!std::isfinite(g)) throw std::invalid_argument("--gravity " + format_number(g) + " is not a finite number");
    if (!std::isfinite(extras.snapshot_every) || extras.snapshot_every < 0)
      throw std::invalid_argument("--snapshot-every " + format_number(extras.snapshot_every) +
                                  " must be finite and not negative");
    if (!extras.gravity.empty() && o.engine == "ed") throw std::invalid_argument("--gravity needs --engine dem");
    const RunFiles files = RunFiles::claim(o.out, o.resume, o.overwrite);
    const int threads = o.threads > 0 ? o.threads : tbb::info::default_concurrency();
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
    if (o.engine == "ed") return run_ed(o, extras, config, files);
    return with_wall_rule(o.bottom_wall, [&](auto bottom_rule) {
      using Rule = typename decltype(bottom_rule)::type;
      return extras.gravity.empty() ? run_dem<Rule, NoBodyForce>(o, extras, config, files)
                                    : run_dem<Rule, UniformGravity>(o, extras, config, files);
    });
  } catch (const std::exception& e) {
    std::fprintf(stderr, "shaker-box: error: %s\n", e.what());
    return 1;
  }
}
