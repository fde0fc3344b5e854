#pragma once
// A sweep's files on --out, owned by the lead rank: claimed as every run's are (RunFiles),
// the results so far (a resumed sweep's first), and one row of /points plus a checkpoint
// per point as it arrives, so a sweep stopped at any moment continues with --resume from
// every point it had.
#include <memory>
#include <string>
#include <vector>

#include "shaker/io/run_files.hpp"
#include "shaker/io/run_output.hpp"
#include "state_point.hpp"
#include "sweep.hpp"

namespace shaker::eos {

class SweepFile {
 public:
  // `identity` names the sweep (its box, plan and lists): a resumed sweep must be the same.
  SweepFile(const std::string& out, bool resume, bool overwrite, const std::string& identity);

  const std::vector<PointResult>& results() const { return results_; }
  // Whether a result for `p` (whose box holds density `n0`) is already here.
  bool has(const SweepPoint& p, double n0) const;
  void add(const PointResult& r);

  RunOutput& output() { return *out_; }
  // Moves the output onto --out and drops the checkpoint.
  void finish();
  const std::string& path() const { return files_.out(); }

 private:
  RunFiles files_;
  std::string identity_;
  std::unique_ptr<RunOutput> out_;
  std::vector<PointResult> results_;
};

}  // namespace shaker::eos
