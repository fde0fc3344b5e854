// shaker-bubble: the paper's Figs. 2-3. A dense homogeneous gas in the metastable band
// above the upper spinodal: after a waiting time a bubble nucleates from the gas's own
// noise, grows at nearly constant speed while two densification fronts run away from it,
// and its size oscillates, damped, when they come back through the periodic boundary.
#include "phase_scene.hpp"

using namespace shaker;

int main(int argc, char** argv) { return phase_scene_main(phase_scene("bubble"), argc, argv); }
