// shaker-coarsening: the paper's Fig. 4. A homogeneous gas inside the spinodal band is
// unstable: several bubbles open with no waiting time, neighbours merge, small ones
// evaporate, and the survivors exchange mass through waves.
#include "phase_scene.hpp"

using namespace shaker;

int main(int argc, char** argv) { return phase_scene_main(phase_scene("coarsening"), argc, argv); }
