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

#include "common/box_effects.hpp"
#include "common/box_scene.hpp"

using namespace shaker;

int main(int argc, char** argv) {
  BoxEffects effects;
  return scene_main(
      "shaker-box", "shaker-box: vibrated granular gas in a box (Argentina, Clerc & Soto, PRL 89, 044301)", argc, argv,
      [&](CLI::App& app) { effects.declare(app); },
      [&](const SceneOptions& o, const std::string& config) {
        const std::optional<UniformGravity> g = effects.checked(o);
        return run_box_scene("shaker-box", o, config, box_observers(o, effects), g);
      });
}
