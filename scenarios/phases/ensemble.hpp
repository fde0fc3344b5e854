#pragma once
// An ensemble of seeds of one scene, for what is stochastic (a nucleation time varies by
// an order of magnitude between seeds): the scene's own command run with seeds s, s + 1,
// ..., s + K - 1, each member a run of its own (its own files, checkpoints and summary,
// `<out stem>-seed<S>.h5`), `jobs` members at a time as child processes, then the
// distribution of the members' summary figures, printed and written to --out.
//
// Running the same command again continues a stopped ensemble: members that completed are
// read, stopped ones resumed, missing ones started. A stop (SIGINT, SIGTERM) is passed on
// to the running members once, so each leaves a checkpoint.
//
// On a cluster the members run as the tasks of a job array: `--member I` runs member I
// alone, as the ensemble would run it (the same command line, so the same bits), and
// `--merge` then writes the ensemble's file from the completed members, running none.
#include <cstdint>
#include <string>
#include <vector>

#include "common/scene_options.hpp"

namespace shaker {

struct EnsembleSettings {
  int members = 0;  // 0: no ensemble, one run
  int jobs = 0;     // members at a time (0: the cores)
  // The summary figures whose distribution over the members is reported.
  std::vector<std::string> figures;
  // One member run alone: its index from 0, or "slurm" for $SLURM_ARRAY_TASK_ID (empty:
  // the whole ensemble).
  std::string member;
  bool merge = false;  // the ensemble's file from its completed members, running none
};

// The output of the member with `seed`: "runs/b.h5" -> "runs/b-seed7.h5".
std::string member_path(const std::string& out, std::uint64_t seed);

// Under an MPI launcher (mpirun -np R), the ranks share the members: rank r runs every
// R-th member left, from the r-th on, and rank 0 alone writes the ensemble's file.

// Runs the ensemble of `o` (o.seed is the first member's seed, o.out the ensemble's file)
// with the command line `argv` of this process, and returns the exit status: 0 when every
// member completed, 130 when stopped, 1 when a member failed. With e.member, this process
// becomes that member's run (exec) and does not return unless it refuses.
int run_ensemble(const std::string& program, const SceneOptions& o, const std::string& config, int argc,
                 char** argv, const EnsembleSettings& e);

}  // namespace shaker
