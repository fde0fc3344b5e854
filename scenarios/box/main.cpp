// shaker-box: the paper's vibrated box. Thermal bottom wall, elastic top wall, periodic
// in x; optional gravity (the tilted-table generalisation). --engine dem (soft disks,
// default) or ed (the event-driven hard-disk reference), with the same observers and
// output. A tall narrow box measures
// the equation of state p_xx(n0); a wide one shows the phase separation in rho(x, t).
#include <CLI/CLI.hpp>
#include <tbb/global_control.h>
#include <tbb/info.h>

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
#include "shaker/observe/collisions.hpp"
#include "shaker/observe/density_field.hpp"
#include "shaker/observe/energy_balance.hpp"
#include "shaker/observe/pressure.hpp"
#include "shaker/observe/profiles.hpp"
#include "shaker/observe/snapshots.hpp"
#include "shaker/observe/temperature.hpp"
#include "shaker/sim/dem_engine.hpp"
#include "shaker/walls/wall_rules.hpp"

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
std::unique_ptr<RunOutput> reopen_stopped_run(const SceneOptions& o, const LoadedCheckpoint& saved,
                                              Observers& observers) {
  auto out = RunOutput::resume(o.out);
  out->truncate(saved.output_rows);
  load_observers(saved.file.id(), observers, *out);
  return out;
}

// Runs `engine` to t_end with the box's observers, then reports.
template <class Engine>
int run_to_end(const SceneOptions& o, const std::string& config, Engine& engine, Observers& observers,
               RunOutput& out) {
  install_stop_handlers();
  RunResult r = run_scene(o, config, engine, observers, out, o.resume);
  if (!r.completed) {
    std::fprintf(stderr, "shaker-box: stopped at t = %g; continue with: shaker-box --out %s --resume\n",
                 engine.time(), o.out.c_str());
    return 130;
  }
  out.finish();
  std::filesystem::remove(checkpoint_path_for(o.out));
  r.summary.print(stdout);
  std::printf("output: %s\n", o.out.c_str());
  return 0;
}

template <class BottomRule, class BodyForce>
int run_dem(const SceneOptions& o, const BoxExtras& extras, const std::string& config) {
  static constexpr PairNeeds needs = PairNeedsOf<Observers>::value;
  using Bottom = Wall<BottomRule>;
  using Top = Wall<SpecularRule>;
  using Engine = DemEngine<Bottom, Top, BodyForce, needs>;

  const ContactSpec contact = o.contact();
  const EngineSettings settings{o.box(), calibrated_law(contact), contact.time_step(), o.skin, o.neighbor_method(),
                                o.reorder_every};
  Bottom bottom{{0.0, 1.0}, {}};
  if constexpr (std::is_same_v<BottomRule, ThermalRule>) bottom.rule = ThermalRule{o.wall_temperature, {o.seed}};
  const Top top{{o.ly, -1.0}, {}};
  BodyForce body_force{};
  if constexpr (has_body_force<BodyForce>) body_force = {extras.gravity[0], extras.gravity[1]};
  Observers observers = make_observers(o, extras);

  std::unique_ptr<RunOutput> out;
  std::unique_ptr<Engine> engine;
  if (o.resume) {
    const LoadedCheckpoint saved = read_checkpoint(checkpoint_path_for(o.out));
    out = reopen_stopped_run(o, saved, observers);
    h5::Handle state = h5::group(saved.file.id(), "/engine");
    engine = std::make_unique<Engine>(settings, read_dem_state(state.get()), bottom, top, body_force);
  } else {
    out = std::make_unique<RunOutput>(o.out, o.overwrite);
    engine = std::make_unique<Engine>(
        settings, initial_state({o.particle_count(), o.initial_temperature, o.seed}, o.box()), bottom, top, body_force);
  }
  record_scene(*out, o, config);
  record_contact_law(*out, settings, contact);
  return run_to_end(o, config, *engine, observers, *out);
}

int run_ed(const SceneOptions& o, const BoxExtras& extras, const std::string& config) {
  if (!extras.gravity.empty()) throw std::invalid_argument("--gravity needs --engine dem");
  const EdSettings settings{o.box(), o.contact().restitution, o.tc_model_time, o.wall_temperature,
                            o.bottom_wall == "thermal", o.seed};
  Observers observers = make_observers(o, extras);
  std::unique_ptr<RunOutput> out;
  std::unique_ptr<EdEngine> engine;
  if (o.resume) {
    const LoadedCheckpoint saved = read_checkpoint(checkpoint_path_for(o.out));
    out = reopen_stopped_run(o, saved, observers);
    h5::Handle state = h5::group(saved.file.id(), "/engine");
    engine = std::make_unique<EdEngine>(settings, read_ed_state(state.get()));
  } else {
    out = std::make_unique<RunOutput>(o.out, o.overwrite);
    engine = std::make_unique<EdEngine>(settings,
                                        initial_state({o.particle_count(), o.initial_temperature, o.seed}, o.box()));
  }
  record_scene(*out, o, config);
  return run_to_end(o, config, *engine, observers, *out);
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
    if (extras.snapshot_every < 0) throw std::invalid_argument("--snapshot-every must not be negative");
    if (o.resume && !std::filesystem::exists(o.out + ".partial"))
      throw std::invalid_argument("--resume: no partial output " + o.out + ".partial");
    const int threads = o.threads > 0 ? o.threads : tbb::info::default_concurrency();
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
    if (o.engine == "ed") return run_ed(o, extras, config);
    const bool thermal = o.bottom_wall == "thermal";
    if (extras.gravity.empty())
      return thermal ? run_dem<ThermalRule, NoBodyForce>(o, extras, config)
                     : run_dem<SpecularRule, NoBodyForce>(o, extras, config);
    return thermal ? run_dem<ThermalRule, UniformGravity>(o, extras, config)
                   : run_dem<SpecularRule, UniformGravity>(o, extras, config);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "shaker-box: error: %s\n", e.what());
    return 1;
  }
}
