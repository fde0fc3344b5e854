// shaker-dense-nucleation: the mirror image of the bubble. A dilute homogeneous gas in the
// metastable band below the lower spinodal (between the lower coexisting density and the
// lower spinodal of the equation of state): dense regions nucleate in the dilute
// background, interact, merge and disappear.
#include "phase_scene.hpp"

using namespace shaker;

int main(int argc, char** argv) { return phase_scene_main(phase_scene("dense-nucleation"), argc, argv); }
