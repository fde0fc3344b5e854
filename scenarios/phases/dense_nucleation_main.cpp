// shaker-dense-nucleation: the mirror image of the bubble. A dilute homogeneous gas in the
// metastable band below the lower spinodal (between the lower coexisting density and the
// lower spinodal of the equation of state): dense regions nucleate in the dilute
// background, interact, merge and disappear.
#include "phase_scene.hpp"

using namespace shaker;

int main(int argc, char** argv) {
  const std::vector<ScenePreset> presets = {
      {"fast", "N = 9840, Lx = 4000, Ly = 30, n0 = 0.082, q = 0.05, to t = 6000: just below its lower spinodal "
               "(docs/scenes.md)",
       {"n0=0.082", "lx=4000", "ly=30", "q=0.05", "tc=0.04", "t-end=6000", "t-equil=100", "rho-every=20", "rho-bin=4",
        "phase-bin=8", "phase-smooth-x=24", "phase-smooth-t=100", "phase-window=1000", "phase-persistence=500",
        "phase-min-width=40", "phase-threshold=0.132"}},
      {"paper", "the paper's box (Lx = 10240, Ly = 100, q = 0.02) at n0 = 0.03, in its dilute metastable band as far "
                "below the lower spinodal as the paper's bubble run is above the upper one",
       {"n0=0.03", "lx=10240", "ly=100", "q=0.02", "t-end=100000", "t-equil=1000", "rho-every=100", "rho-bin=10",
        "phase-bin=10", "phase-smooth-x=50", "phase-smooth-t=500", "phase-window=10000", "phase-persistence=2000",
        "phase-min-width=100", "phase-threshold=0.0743"}},
  };
  return phase_scene_main("shaker-dense-nucleation",
                          "shaker-dense-nucleation: dense regions nucleate in a dilute metastable vibrated granular "
                          "gas (the low-density side of Argentina, Clerc & Soto, PRL 89, 044301)",
                          presets, argc, argv);
}
