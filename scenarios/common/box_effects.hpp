#pragma once
// What every box scene offers beside the shared flags: its optional effects (gravity,
// particle snapshots), their flags and checks, and the observers every box scene runs.
// A scene adds its own observers after these (the phase scenes: the phase observer).
#include <CLI/CLI.hpp>

#include <optional>
#include <tuple>
#include <vector>

#include "scene_options.hpp"
#include "shaker/observe/collisions.hpp"
#include "shaker/observe/density_field.hpp"
#include "shaker/observe/energy_balance.hpp"
#include "shaker/observe/pressure.hpp"
#include "shaker/observe/profiles.hpp"
#include "shaker/observe/snapshots.hpp"
#include "shaker/observe/temperature.hpp"

namespace shaker {

struct BoxEffects {
  std::vector<double> gravity;  // --gravity gx gy; empty: none
  double snapshot_every = 0;    // --snapshot-every; 0: none

  void declare(CLI::App& app) {
    app.add_option("--gravity", gravity, "uniform gravity gx gy (default: none)")->expected(2);
    app.add_option("--snapshot-every", snapshot_every, "interval of particle snapshots (0: none)")
        ->capture_default_str();
  }
  // The gravity the flags give; throws std::invalid_argument, naming the flag, for values
  // the run cannot take.
  std::optional<UniformGravity> checked(const SceneOptions& o) const {
    check_snapshot_every(snapshot_every, o.rho_every);
    return gravity_of(gravity);
  }
};

// The observers of every box scene, then the scene's own `extra`.
template <class... Extra>
auto box_observers(const SceneOptions& o, const BoxEffects& effects, Extra... extra) {
  return std::tuple{TemperatureObserver{},          PressureObserver{},
                    CollisionObserver{},            EnergyBalanceObserver{},
                    ProfileObserver{o.profile_bin}, DensityFieldObserver{o.rho_bin},
                    SnapshotObserver{effects.snapshot_every}, std::move(extra)...};
}

// The same less the observers that read pair tallies (pressure: the virial; collisions:
// the contacts begun; energy balance: the energy lost in contacts), which the time-stepped
// engine otherwise accumulates in every step's force loop: what the others cost is paid
// at the samples only. The run's trajectory is the same.
template <class... Extra>
auto box_observers_without_pair_tallies(const SceneOptions& o, const BoxEffects& effects, Extra... extra) {
  return std::tuple{TemperatureObserver{}, ProfileObserver{o.profile_bin}, DensityFieldObserver{o.rho_bin},
                    SnapshotObserver{effects.snapshot_every}, std::move(extra)...};
}

}  // namespace shaker
