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
      paper_preset("the paper's box (Lx = 10240, Ly = 100, q = 0.02) at n0 = 0.03, in its dilute metastable band as far "
                   "below the lower spinodal as the paper's bubble run is above the upper one",
                   0.0743, {"n0=0.03", "q=0.02"}),
  };
  return phase_scene_main("shaker-dense-nucleation",
                          "shaker-dense-nucleation: dense regions nucleate in a dilute metastable vibrated granular "
                          "gas (the low-density side of Argentina, Clerc & Soto, PRL 89, 044301)",
                          presets, argc, argv);
}
