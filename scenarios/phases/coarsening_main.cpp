// shaker-coarsening: the paper's Fig. 4. A homogeneous gas inside the spinodal band is
// unstable: several bubbles open with no waiting time, neighbours merge, small ones
// evaporate, and the survivors exchange mass through waves.
#include "phase_scene.hpp"

using namespace shaker;

int main(int argc, char** argv) {
  const std::vector<ScenePreset> presets = {
      {"fast", "N = 9000, Lx = 2000, Ly = 30, n0 = 0.15, q = 0.05, to t = 4000: inside its spinodal band "
               "(docs/scenes.md)",
       {"n0=0.15", "lx=2000", "ly=30", "q=0.05", "tc=0.04", "t-end=4000", "t-equil=100", "rho-every=20", "rho-bin=4",
        "phase-bin=8", "phase-smooth-x=24", "phase-smooth-t=100", "phase-window=1000", "phase-persistence=500",
        "phase-min-width=40", "phase-threshold=0.132"}},
      {"paper", "the paper's run: N = 153600, Lx = 10240, Ly = 100, n0 = 0.15, q = 0.01, to t = 1e5",
       {"n0=0.15", "lx=10240", "ly=100", "q=0.01", "t-end=100000", "t-equil=1000", "rho-every=100", "rho-bin=10",
        "phase-bin=10", "phase-smooth-x=50", "phase-smooth-t=500", "phase-window=10000", "phase-persistence=2000",
        "phase-min-width=100", "phase-threshold=0.0963"}},
  };
  return phase_scene_main("shaker-coarsening",
                          "shaker-coarsening: spinodal decomposition of a vibrated granular gas into bubbles that "
                          "merge and coarsen (Argentina, Clerc & Soto, PRL 89, 044301, Fig. 4)",
                          presets, argc, argv);
}
