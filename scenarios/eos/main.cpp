// shaker-eos: the equation of state p_xx(n0) of the paper's tall narrow box over lists of
// densities, dissipations and seeds, and its van der Waals analysis: per q, whether
// p_xx(n0) has a loop, its spinodals, Maxwell point and coexisting densities with
// bootstrap errors over the seeds; over q, the critical point. docs/eos.md.
#include "command.hpp"

int main(int argc, char** argv) { return shaker::eos::eos_command(argc, argv); }
