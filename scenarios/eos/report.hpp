#pragma once
// The sweep's van der Waals analysis, printed and stored: per q, whether p_xx(n0) has a
// loop, its spinodals, Maxwell point and coexisting densities with bootstrap errors over
// the seeds (under /analysis/q<k>); over q, the critical point (in the summary).
#include <vector>

#include "shaker/analysis/equation_of_state.hpp"
#include "shaker/io/run_output.hpp"
#include "state_point.hpp"

namespace shaker::eos {

// The results may come in any order (as the points finished): the analysis sorts them by
// (q, n0, seed) first, so the same points give the same bootstrap and the same report.
// `out` null: printed and summarised only.
void report_analysis(std::vector<PointResult> results, const analysis::LoopSettings& loop, RunOutput* out,
                     Summary& summary);

}  // namespace shaker::eos
