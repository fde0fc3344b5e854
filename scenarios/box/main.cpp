// shaker-box: the paper's vibrated box. Thermal bottom wall (or any registered rule:
// --bottom-wall), elastic top wall, periodic in x; optional gravity (the tilted-table
// generalisation). --engine dem (soft disks, default) or ed (the event-driven hard-disk
// reference), with the same observers and output. A tall narrow box measures the
// equation of state p_xx(n0); a wide one shows the phase separation in rho(x, t).
#include <cmath>
#include <optional>
#include <stdexcept>
#include <tuple>
#include <vector>

#include "common/box_scene.hpp"
#include "shaker/observe/collisions.hpp"
#include "shaker/observe/density_field.hpp"
#include "shaker/observe/energy_balance.hpp"
#include "shaker/observe/pressure.hpp"
#include "shaker/observe/profiles.hpp"
#include "shaker/observe/snapshots.hpp"
#include "shaker/observe/temperature.hpp"

using namespace shaker;

int main(int argc, char** argv) {
  std::vector<double> gravity;  // empty: no gravity
  double snapshot_every = 0;
  auto declare = [&](CLI::App& app) {
    app.add_option("--gravity", gravity, "uniform gravity gx gy (default: none)")->expected(2);
    app.add_option("--snapshot-every", snapshot_every, "interval of particle snapshots (0: none)")
        ->capture_default_str();
  };
  return scene_main(
      "shaker-box", "shaker-box: vibrated granular gas in a box (Argentina, Clerc & Soto, PRL 89, 044301)", argc, argv,
      declare, [&](const SceneOptions& o, const std::string& config) {
        const std::optional<UniformGravity> g = gravity_of(gravity);
        check_snapshot_every(snapshot_every, o.rho_every);
        const std::tuple observers{TemperatureObserver{},          PressureObserver{},
                                   CollisionObserver{},            EnergyBalanceObserver{},
                                   ProfileObserver{o.profile_bin}, DensityFieldObserver{o.rho_bin},
                                   SnapshotObserver{snapshot_every}};
        return run_box_scene("shaker-box", o, config, observers, g);
      });
}
