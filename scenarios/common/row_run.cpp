#include "common/row_run.hpp"

#include <filesystem>
#include <stdexcept>

#include "shaker/io/checkpoint.hpp"
#include "shaker/io/h5_file.hpp"

namespace shaker {

namespace {

// The state such a checkpoint holds is the output's rows (output_rows); its groups only
// say so.
void save_rows_state(hid_t file) {
  h5::Handle engine = h5::group(file, "/engine");
  h5::set_attribute(engine.get(), "holds", std::string("nothing: the finished jobs are the output's rows"));
  h5::Handle observers = h5::group(file, "/observers");
}

}  // namespace

RowRun::RowRun(const std::string& out, bool resume, bool overwrite, const std::string& identity)
    : files_(RunFiles::claim(out, resume, overwrite)), identity_(identity) {
  if (resume) {
    const LoadedCheckpoint saved = read_checkpoint(files_.checkpoint());
    if (saved.config != identity_)
      throw std::invalid_argument("--resume: the stopped run was " + saved.config + "; this one is " + identity_);
    out_ = RunOutput::resume(files_.out());
    out_->truncate(saved.output_rows);
  } else {
    out_ = std::make_unique<RunOutput>(files_.out(), RunFiles::new_run_id());
    h5::Handle root = out_->group("/");
    h5::set_attribute(root.get(), "config", identity_);
  }
}

void RowRun::commit() {
  out_->keep_for_checkpoint();
  write_checkpoint(files_.checkpoint(), identity_, out_->row_counts(), save_rows_state);
}

void RowRun::finish() {
  out_->finish();
  std::filesystem::remove(files_.checkpoint());
}

}  // namespace shaker
