// shaker-tilted: the phase separation on an inclined table. Tilting the table about the x
// axis gives a gravity along -y, towards the thermal wall: it pulls the cold dense gas
// down into the hot layer, and the separation survives while m g Ly stays well below the
// wall temperature and stops where it does not (docs/scenes.md: a sweep of g). The
// presets put m g Ly = 0.03 T_wall on the coarsening boxes. A gravity along the periodic x
// (--gravity gx 0) is a Galilean boost: the gas falls as a whole and, in its own frame
// (where the phase observer looks), separates exactly as on the flat table. Both engines:
// the event-driven one flies its disks on parabolas (FallingEdEngine).
#include "phase_scene.hpp"

using namespace shaker;

int main(int argc, char** argv) {
  const std::vector<ScenePreset> presets = {
      fast_preset("the fast coarsening box tilted towards its thermal wall: gravity 1e-3 along -y, m g Ly = 0.03 "
                  "T_wall",
                  {"n0=0.15", "lx=2000", "gravity=[0,-1e-3]", "t-end=4000"}),
      paper_preset("the paper's Fig. 4 box tilted towards its thermal wall: gravity 3e-4 along -y, m g Ly = 0.03 "
                   "T_wall",
                   0.0963, {"n0=0.15", "q=0.01", "gravity=[0,-3e-4]"}),
  };
  return phase_scene_main("shaker-tilted",
                          "shaker-tilted: the phase separation of a vibrated granular gas on an inclined table "
                          "(gravity along -y, towards the thermal wall, or along x)",
                          presets, argc, argv);
}
