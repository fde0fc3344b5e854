#pragma once
// A sweep's files on --out, owned by the lead rank (a RowRun): the results so far (a
// resumed sweep's first), and one row of /points plus a checkpoint per point as it
// arrives, so a sweep stopped at any moment continues with --resume from every point it
// had.
#include <string>
#include <vector>

#include "common/row_run.hpp"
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
  // Every result of `rs`, committed once (a merge's).
  void add_all(const std::vector<PointResult>& rs);

  RunOutput& output() { return run_.output(); }
  void finish() { run_.finish(); }
  const std::string& path() const { return run_.path(); }

 private:
  RowRun run_;
  std::vector<PointResult> results_;
};

}  // namespace shaker::eos
