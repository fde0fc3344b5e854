#pragma once
// What the run loop (scenarios/common/run_scene.hpp) asks of an observer. Optional
// members, which the loop looks for: `field_cadence` (true: sampled on the --rho-every
// grid instead of --sample-every) and `write(const SampleView&, RunOutput&)` (called once
// at the end of a completed run).
#include <hdf5.h>

#include <concepts>
#include <string_view>

#include "shaker/io/run_output.hpp"
#include "shaker/observe/sample_view.hpp"
#include "shaker/sim/pair_needs.hpp"

namespace shaker {

template <class O>
concept Observer = requires(O o, const O& co, const SampleView& v, RunOutput& out, Summary& summary, hid_t group) {
  { O::pair_needs } -> std::convertible_to<PairNeeds>;  // the pair tallies it reads from the ledger
  { O::name } -> std::convertible_to<std::string_view>;  // its checkpoint group
  // The datasets and groups of the run's file it writes (docs/output.md), by path.
  { O::outputs.size() } -> std::convertible_to<std::size_t>;
  { O::outputs[0] } -> std::convertible_to<std::string_view>;
  o.sample(v, out);                                      // at each sampling time
  co.summarize(v, summary);                              // the summary lines, however the run ended
  co.save(group);                                        // its accumulators, into a checkpoint
  o.load(group, out);                                    // and back
};

}  // namespace shaker
