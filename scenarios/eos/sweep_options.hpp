#pragma once
// What a shaker-eos sweep is asked: its lists of q and n0, seeds, presets and the checks
// on them made before any work, and the text that identifies a sweep, so that a resumed
// sweep, or a part merged into one, is the same sweep.
#include <cstdint>
#include <string>
#include <vector>

#include "common/scene_options.hpp"
#include "shaker/analysis/equation_of_state.hpp"
#include "state_point.hpp"

namespace shaker::eos {

struct SweepOptions {
  std::vector<double> n0, q;
  int seeds = 4;
  std::uint64_t first_seed = 1;
  int jobs = 0;  // 0: all cores
  std::string preset;
  analysis::LoopSettings loop;
};

// Sets the preset `name`'s values (fast, paper); throws std::invalid_argument for another.
void apply_preset(const std::string& name, SweepOptions& s, SceneOptions& o, PointPlan& plan);
// What identifies a sweep: a resumed one must be the same.
std::string describe(const SweepOptions& s, const SceneOptions& o, const PointPlan& plan);
// The analysis flags, checked before any work (a sweep's and --report's alike).
void check_analysis(const analysis::LoopSettings& loop);
// A sweep's plan and size, before any work.
void check_sweep(const SweepOptions& s, const PointPlan& plan);

}  // namespace shaker::eos
