// shaker-box: the paper's vibrated box. Thermal bottom wall, elastic top wall, periodic
// in x; optional gravity (the tilted-table generalisation). A tall narrow box measures
// the equation of state p_xx(n0); a wide one shows the phase separation in rho(x, t).
#include <CLI/CLI.hpp>
#include <tbb/global_control.h>
#include <tbb/info.h>

#include <cstdio>
#include <exception>
#include <tuple>

#include "common/run_scene.hpp"
#include "common/scene_options.hpp"
#include "common/scene_record.hpp"
#include "shaker/init/initial_state.hpp"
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

template <class BottomRule, class BodyForce>
int run(const SceneOptions& o, const BoxExtras& extras, const std::string& config_text) {
  using Observers = std::tuple<TemperatureObserver, PressureObserver, CollisionObserver, EnergyBalanceObserver,
                               ProfileObserver, DensityFieldObserver, SnapshotObserver>;
  static constexpr PairNeeds needs = PairNeedsOf<Observers>::value;
  using Bottom = Wall<BottomRule>;
  using Top = Wall<SpecularRule>;

  const ContactSpec contact = o.contact();
  EngineSettings settings{o.box(), calibrated_law(contact), contact.time_step(), o.skin, o.neighbor_method(),
                          o.reorder_every};
  Bottom bottom{{0.0, 1.0}, {}};
  if constexpr (std::is_same_v<BottomRule, ThermalRule>) bottom.rule = ThermalRule{o.wall_temperature, {o.seed}};
  const Top top{{o.ly, -1.0}, {}};
  BodyForce body_force{};
  if constexpr (has_body_force<BodyForce>) body_force = {extras.gravity[0], extras.gravity[1]};

  RunOutput out(o.out, o.overwrite);
  record_scene(out, o, settings, contact, config_text);
  DemEngine<Bottom, Top, BodyForce, needs> engine(
      settings, initial_state({o.particle_count(), o.initial_temperature, o.seed}, o.box()), bottom, top, body_force);
  Observers observers{TemperatureObserver{},         PressureObserver{},
                      CollisionObserver{},           EnergyBalanceObserver{},
                      ProfileObserver{o.profile_bin}, DensityFieldObserver{o.rho_bin},
                      SnapshotObserver{extras.snapshot_every}};
  install_stop_handlers();
  RunResult r = run_scene(o, engine, observers, out);
  if (!r.completed) {
    out.flush();
    std::fprintf(stderr, "shaker-box: stopped at t = %g; partial output kept in %s\n", engine.time(),
                 out.partial_path().c_str());
    return 130;
  }
  out.finish();
  r.summary.print(stdout);
  std::printf("output: %s\n", o.out.c_str());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"shaker-box: vibrated granular gas in a box (Argentina, Clerc & Soto, PRL 89, 044301)", "shaker-box"};
  SceneOptions o;
  add_scene_options(app, o);
  BoxExtras extras;
  app.add_option("--gravity", extras.gravity, "uniform gravity gx gy (default: none)")->expected(2);
  app.add_option("--snapshot-every", extras.snapshot_every, "interval of particle snapshots (0: none)")
      ->capture_default_str();
  if (auto code = parse_scene_options(app, argc, argv)) return *code;
  try {
    validate(o);
    if (extras.snapshot_every < 0) throw std::invalid_argument("--snapshot-every must not be negative");
    const int threads = o.threads > 0 ? o.threads : tbb::info::default_concurrency();
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
    const std::string config_text = app.config_to_str(true, false);
    const bool thermal = o.bottom_wall == "thermal";
    if (extras.gravity.empty())
      return thermal ? run<ThermalRule, NoBodyForce>(o, extras, config_text)
                     : run<SpecularRule, NoBodyForce>(o, extras, config_text);
    return thermal ? run<ThermalRule, UniformGravity>(o, extras, config_text)
                   : run<SpecularRule, UniformGravity>(o, extras, config_text);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "shaker-box: error: %s\n", e.what());
    return 1;
  }
}
