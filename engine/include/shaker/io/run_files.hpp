#pragma once
// The files of one run on --out, and the run's exclusive claim on them:
//   <out>             the complete result (appears only when the run completes)
//   <out>.partial     the output being written
//   <out>.checkpoint  the state to continue a stopped run from
//   <out>.checkpoint.output  the output as it stood at that checkpoint (run_output.hpp)
//   <out>.lock        held (flock) while a run owns the files above
// A second run on the same --out is refused while the first holds the lock; the kernel
// drops the lock when a process dies, so a killed run never blocks the next one.
#include <cstdint>
#include <string>

namespace shaker {

// Where the copy of the output kept with the checkpoint of the run on `out` lives.
inline std::string checkpoint_output_path_for(const std::string& out) { return out + ".checkpoint.output"; }

class RunFiles {
 public:
  // Checks that `out` can hold a result, then takes the lock. Throws std::invalid_argument
  // with a one-line message naming --out when it cannot: an empty name, a name ending in
  // '/', a path that exists and is not a regular file (directory, device, fifo, socket),
  // a dangling symbolic link, a parent that cannot be created or written, another run
  // holding the lock, or files the run may not take: a new run (not `resume`) refuses an
  // existing result and a stopped run's files unless `overwrite` (then it discards the
  // stopped run's files at once, and replaces the result when it completes); a resumed
  // run needs the stopped run's .checkpoint and its output (.checkpoint.output, or
  // .partial), and refuses an existing result unless `overwrite`; a name too long for the
  // run's files (check_name_length). A symbolic link is followed: the result replaces the
  // file it points to (the link stays) and the run's other files live beside that file.
  static RunFiles claim(const std::string& out, bool resume, bool overwrite);

  RunFiles(RunFiles&& other) noexcept;
  RunFiles& operator=(RunFiles&&) = delete;
  RunFiles(const RunFiles&) = delete;
  ~RunFiles();  // releases the lock and removes the lock file

  const std::string& out() const { return out_; }  // symbolic links resolved
  std::string partial() const { return out_ + ".partial"; }
  std::string checkpoint() const { return out_ + ".checkpoint"; }
  std::string checkpoint_output() const { return checkpoint_output_path_for(out_); }
  std::string lock() const { return out_ + ".lock"; }

  // Throws std::invalid_argument (`flag_text`: what to blame) when the longest name of the
  // run's files on `out` (<out>.checkpoint.output.tmp, written while a checkpoint is
  // saved) would exceed what a file name may have in its directory: the run would
  // otherwise fail at its first checkpoint, with a raw system error.
  static void check_name_length(const std::string& out, const std::string& flag_text);

  // Where the run's files are for --out `out`: a symbolic link resolved, else `out`.
  static std::string resolve(const std::string& out);

  // A fresh 64-bit identity for a new run, written into its output and its checkpoints so
  // that --resume never splices files of two different runs.
  static std::string new_run_id();

 private:
  RunFiles(std::string out, int lock_fd) : out_(std::move(out)), lock_fd_(lock_fd) {}
  std::string out_;
  int lock_fd_ = -1;
};

}  // namespace shaker
