// shaker-tilted: the phase separation on an inclined table. A small gravity along x (the
// table tilted about the y axis) or along -y pulls the gas; the separation survives while
// m g L stays well below the wall temperature and stops where it does not. The fast
// preset is the coarsening box with g_x m Lx = 0.2 T_wall; sweep --gravity to find where
// the bubbles go (DEM only: the event-driven engine has no body force).
#include "phase_scene.hpp"

using namespace shaker;

int main(int argc, char** argv) {
  const std::vector<ScenePreset> presets = {
      {"fast", "the fast coarsening box tilted along x: gravity 1e-4, m g Lx = 0.2 T_wall",
       {"n0=0.15", "lx=2000", "ly=30", "q=0.05", "tc=0.04", "gravity=[1e-4,0]", "t-end=4000", "t-equil=100", "rho-every=20",
        "rho-bin=4", "phase-bin=8", "phase-smooth-x=24", "phase-smooth-t=100", "phase-window=1000",
        "phase-persistence=500", "phase-min-width=40", "phase-threshold=0.132"}},
      {"paper", "the paper's Fig. 4 box tilted along x: gravity 2e-5, m g Lx = 0.2 T_wall",
       {"n0=0.15", "lx=10240", "ly=100", "q=0.01", "gravity=[2e-5,0]", "t-end=100000", "t-equil=1000",
        "rho-every=100", "rho-bin=10", "phase-bin=10", "phase-smooth-x=50", "phase-smooth-t=500",
        "phase-window=10000", "phase-persistence=2000", "phase-min-width=100", "phase-threshold=0.0963"}},
  };
  return phase_scene_main("shaker-tilted",
                          "shaker-tilted: the phase separation of a vibrated granular gas on an inclined table "
                          "(gravity along x or -y)",
                          presets, argc, argv);
}
