#pragma once
// The HDF5 file of one run (layout in docs/output.md). It is written as <path>.partial and
// renamed to <path> only when the run completes and every write, flush and close has
// succeeded, so an existing result is never replaced by a partial or damaged one. Whether
// <path> may be replaced, and who owns these files, is RunFiles' business (run_files.hpp).
//
// HDF5 rewrites a file in place (a compressed chunk, an index node) and is not safe
// against a kill in the middle of a write: a run killed while it flushes can leave a
// .partial that no longer reads. So each checkpoint keeps a synced copy of the output as
// it stood, <path>.checkpoint.output, and a resumed run starts from that copy; whatever
// happened to .partial after the checkpoint is recomputed anyway.
#include <map>
#include <memory>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include "shaker/io/h5_file.hpp"
#include "shaker/io/run_files.hpp"

namespace shaker {

// Ordered name: value pairs, printed as the run summary and stored as attributes.
struct Summary {
  struct Entry {
    std::string name;
    double number = 0;
    std::string text;
    bool is_text = false;
  };
  std::vector<Entry> entries;
  void add(const std::string& name, double v) { entries.push_back({name, v, {}, false}); }
  void add(const std::string& name, const std::string& v) { entries.push_back({name, 0, v, true}); }
  void print(std::FILE* out) const;
  void write(hid_t loc) const;
};

// A failed write, flush or close of the output, with the file and the system's reason.
struct OutputError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

class RunOutput {
 public:
  // Creates <path>.partial (which must not exist) for the run `run_id`; the file <path>
  // itself appears only at finish().
  RunOutput(const std::string& path, const std::string& run_id, double flush_seconds = 5);
  // Opens a stopped run's output to continue it: the copy kept with its checkpoint, put in
  // place of .partial, or .partial itself where the checkpoint has no copy (one written
  // before checkpoints kept one).
  static std::unique_ptr<RunOutput> resume(const std::string& path, double flush_seconds = 5);
  ~RunOutput();

  hid_t file() const { return file_.id(); }
  h5::Handle group(const std::string& path) const { return h5::group(file_.id(), path); }

  // Appends one value to /timeseries/<name> (or to the 1D dataset at an absolute path),
  // or one row to the 2D dataset at `path`.
  void append(const std::string& name, double value);
  void append_row(const std::string& path, std::span<const double> row, std::size_t chunk_rows = 16);
  // Rows held by each appendable dataset, and dropping rows written after a checkpoint.
  std::map<std::string, std::size_t> row_counts() const;
  void truncate(const std::map<std::string, std::size_t>& rows);

  void flush_if_due();
  void flush();
  // Flushes and copies the output to checkpoint_output_path_for(path()), durably: called
  // just before a checkpoint is written, so that the copy holds at least the rows the
  // checkpoint records (a kill between the two leaves a copy a checkpoint ahead, which
  // truncate() cuts back).
  void keep_for_checkpoint();
  // Flushes, closes and renames <path>.partial to <path>, then removes the checkpoint's
  // copy; throws OutputError (and leaves <path> as it was) if any of that fails.
  void finish();
  const std::string& path() const { return path_; }
  std::string run_id() const;
  std::string partial_path() const { return path_ + ".partial"; }

 private:
  RunOutput() = default;
  std::string path_;
  double flush_seconds_ = 5;
  double last_flush_ = 0;
  h5::File file_;
  std::map<std::string, h5::AppendableDataset> sets_;
  bool finished_ = false;
};

}  // namespace shaker
