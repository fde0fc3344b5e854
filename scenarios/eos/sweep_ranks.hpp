#pragma once
// A sweep's points over the processes of an MPI launcher (one process without one): each
// rank runs its share, the lead writes every result into the sweep's file.
#include <cstddef>
#include <vector>

#include "common/ranks.hpp"
#include "common/scene_options.hpp"
#include "state_point.hpp"
#include "sweep.hpp"
#include "sweep_file.hpp"

namespace shaker::eos {

// Runs this rank's share of `todo` (every size-th point from its rank) with `jobs` points
// at a time, handing each result to the lead, which adds it to `file` (null on the
// others). Stops, on every rank, at a signal or once the lead has `max_points` (0: no
// limit) new results. Returns whether every point of the sweep now has a result (on the
// lead) or every point of this share ran (on a follower).
bool run_share(Ranks& ranks, SweepFile* file, const SceneOptions& o, const PointPlan& plan,
               const std::vector<SweepPoint>& todo, int jobs, std::size_t max_points, bool quiet);

}  // namespace shaker::eos
