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

int main(int argc, char** argv) { return phase_scene_main(phase_scene("tilted"), argc, argv); }
