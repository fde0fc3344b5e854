// shaker-normal-form: the van der Waals normal form of the paper (Argentina, Clerc & Soto,
// PRL 89, 044301, Eq. 4), d_tt u = d_xx (eps u + u^3 - d_xx u + nu d_t u), on a periodic
// domain: the macroscopic model of the vibrated gas (docs/physics.md). Writes u(x, t),
// j(x, t), the Lyapunov functional H(t) and the bubble count (docs/output.md).
#include "command.hpp"

int main(int argc, char** argv) { return shaker::continuum::normal_form_command(argc, argv); }
