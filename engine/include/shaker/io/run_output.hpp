#pragma once
// The HDF5 file of one run (layout in docs/output.md). It is written as <path>.partial and
// renamed to <path> only when the run completes and every write, flush and close has
// succeeded, so an existing result is never replaced by a partial or damaged one; a killed
// run leaves the .partial file with everything flushed so far. Whether <path> may be
// replaced, and who owns these files, is RunFiles' business (run_files.hpp).
#include <map>
#include <memory>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include "shaker/io/h5_file.hpp"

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
  // Opens a run's .partial file to continue it.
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
  // Flushes, closes and renames <path>.partial to <path>; throws OutputError (and leaves
  // <path> as it was) if any of that fails.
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
