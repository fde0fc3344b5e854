// shaker-tilted: the phase separation on an inclined table. A small gravity along x (the
// table tilted about the y axis) or along -y pulls the gas; the separation survives while
// m g L stays well below the wall temperature and stops where it does not. The fast
// preset is the coarsening box with g_x m Lx = 0.2 T_wall; sweep --gravity to find where
// the bubbles go (DEM only: the event-driven engine has no body force).
#include "phase_scene.hpp"

using namespace shaker;

int main(int argc, char** argv) {
  const std::vector<ScenePreset> presets = {
      fast_preset("the fast coarsening box tilted along x: gravity 1e-4, m g Lx = 0.2 T_wall",
                  {"n0=0.15", "lx=2000", "gravity=[1e-4,0]", "t-end=4000"}),
      paper_preset("the paper's Fig. 4 box tilted along x: gravity 2e-5, m g Lx = 0.2 T_wall",
                   0.0963, {"n0=0.15", "q=0.01", "gravity=[2e-5,0]"}),
  };
  return phase_scene_main("shaker-tilted",
                          "shaker-tilted: the phase separation of a vibrated granular gas on an inclined table "
                          "(gravity along x or -y)",
                          presets, argc, argv);
}
