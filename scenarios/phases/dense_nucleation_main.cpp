// shaker-dense-nucleation: the mirror image of the bubble. A dilute homogeneous gas in the
// metastable band below the lower spinodal (between the lower coexisting density and the
// lower spinodal of the equation of state): dense regions nucleate in the dilute
// background, interact, merge and disappear.
#include "phase_scene.hpp"

using namespace shaker;

int main(int argc, char** argv) {
  const std::vector<ScenePreset> presets = {
      fast_preset("N = 9840, Lx = 4000, Ly = 30, n0 = 0.082, q = 0.05, to t = 6000: just below its lower spinodal "
                  "(docs/scenes.md)",
                  {"n0=0.082", "lx=4000", "t-end=6000"}),
      paper_count_preset("the paper's protocol: N = 153600 and Ly = 100 at q = 0.02, the density lowered (Lx = N / "
                         "(n0 Ly): 51200 at the preset's n0 = 0.03, in the dilute metastable band as far below the "
                         "lower spinodal as the paper's bubble run is above the upper one), to t = 1e5",
                         0.0743, 153600, {"n0=0.03", "q=0.02"}),
  };
  return phase_scene_main("shaker-dense-nucleation",
                          "shaker-dense-nucleation: dense regions nucleate in a dilute metastable vibrated granular "
                          "gas (the low-density side of Argentina, Clerc & Soto, PRL 89, 044301)",
                          presets, argc, argv);
}
