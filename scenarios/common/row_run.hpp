#pragma once
// The files of a run whose result is rows of independent jobs (the points of a sweep,
// the cells of a diagram): claimed as every run's are (RunFiles), one checkpoint per
// commit naming the rows written so far, so a run stopped at any moment continues with
// --resume from every row it had committed (a row written after the last commit is
// dropped and its job runs again).
#include <memory>
#include <string>

#include "shaker/io/run_files.hpp"
#include "shaker/io/run_output.hpp"

namespace shaker {

class RowRun {
 public:
  // `identity` names the run (its settings and lists): a resumed run must be the same.
  RowRun(const std::string& out, bool resume, bool overwrite, const std::string& identity);

  RunOutput& output() { return *out_; }
  const RunOutput& output() const { return *out_; }
  // Flushes the rows written so far and checkpoints them.
  void commit();
  // Moves the output onto --out and drops the checkpoint.
  void finish();
  const std::string& path() const { return files_.out(); }

 private:
  RunFiles files_;
  std::string identity_;
  std::unique_ptr<RunOutput> out_;
};

}  // namespace shaker
