// shaker-bubble: the paper's Figs. 2-3. A dense homogeneous gas in the metastable band
// above the upper spinodal: after a waiting time a bubble nucleates from the gas's own
// noise, grows at nearly constant speed while two densification fronts run away from it,
// and its size oscillates, damped, when they come back through the periodic boundary.
#include "phase_scene.hpp"

using namespace shaker;

int main(int argc, char** argv) {
  const std::vector<ScenePreset> presets = {
      fast_preset("N = 14040, Lx = 1800, Ly = 30, n0 = 0.26, q = 0.05, to t = 4000: as far above its upper spinodal as the "
                  "paper's run (docs/scenes.md)",
                  {"n0=0.26", "lx=1800", "t-end=4000"}),
      paper_preset("the paper's run: N = 153600, Lx = 10240, Ly = 100, n0 = 0.15, q = 0.02, to t = 1e5",
                   0.0743, {"n0=0.15", "q=0.02"}),
  };
  return phase_scene_main("shaker-bubble",
                          "shaker-bubble: a bubble nucleates in a metastable vibrated granular gas and oscillates "
                          "(Argentina, Clerc & Soto, PRL 89, 044301, Figs. 2-3)",
                          presets, argc, argv);
}
