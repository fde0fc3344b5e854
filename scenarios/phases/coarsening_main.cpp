// shaker-coarsening: the paper's Fig. 4. A homogeneous gas inside the spinodal band is
// unstable: several bubbles open with no waiting time, neighbours merge, small ones
// evaporate, and the survivors exchange mass through waves.
#include "phase_scene.hpp"

using namespace shaker;

int main(int argc, char** argv) {
  const std::vector<ScenePreset> presets = {
      fast_preset("N = 9000, Lx = 2000, Ly = 30, n0 = 0.15, q = 0.05, to t = 4000: inside its spinodal band (docs/scenes.md)",
                  {"n0=0.15", "lx=2000", "t-end=4000"}),
      paper_preset("the paper's run: N = 153600, Lx = 10240, Ly = 100, n0 = 0.15, q = 0.01, to t = 1e5",
                   0.0963, {"n0=0.15", "q=0.01"}),
  };
  return phase_scene_main("shaker-coarsening",
                          "shaker-coarsening: spinodal decomposition of a vibrated granular gas into bubbles that "
                          "merge and coarsen (Argentina, Clerc & Soto, PRL 89, 044301, Fig. 4)",
                          presets, argc, argv);
}
