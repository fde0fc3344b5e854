#include "sweep_file.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <stdexcept>

#include "shaker/io/checkpoint.hpp"
#include "shaker/io/h5_file.hpp"

namespace shaker::eos {

namespace {

// A sweep's checkpoint: its state is the rows of the finished points (output_rows), so
// the groups a checkpoint holds only say so.
void save_sweep_state(hid_t file) {
  h5::Handle engine = h5::group(file, "/engine");
  h5::set_attribute(engine.get(), "holds", std::string("nothing: the finished points are the output's rows"));
  h5::Handle observers = h5::group(file, "/observers");
}

}  // namespace

SweepFile::SweepFile(const std::string& out, bool resume, bool overwrite, const std::string& identity)
    : files_(RunFiles::claim(out, resume, overwrite)), identity_(identity) {
  if (resume) {
    // The checkpoint holds the rows of every point finished before it: a point whose row
    // was flushed after it (killed in between) is run again.
    const LoadedCheckpoint saved = read_checkpoint(files_.checkpoint());
    if (saved.config != identity_)
      throw std::invalid_argument("--resume: the stopped sweep was " + saved.config + "; this one is " + identity_);
    out_ = RunOutput::resume(files_.out());
    out_->truncate(saved.output_rows);
    results_ = read_results(*out_);
  } else {
    out_ = std::make_unique<RunOutput>(files_.out(), RunFiles::new_run_id());
    h5::Handle root = out_->group("/");
    h5::set_attribute(root.get(), "sweep", identity_);
  }
}

bool SweepFile::has(const SweepPoint& p, double n0) const {
  return std::any_of(results_.begin(), results_.end(), [&](const PointResult& r) {
    return r.seed == p.seed && std::abs(r.q - p.q) <= 1e-12 * p.q + 1e-15 && std::abs(r.n0 - n0) <= 1e-12;
  });
}

void SweepFile::add(const PointResult& r) {
  append_result(*out_, r);
  out_->flush();
  write_checkpoint(files_.checkpoint(), identity_, out_->row_counts(), save_sweep_state);
  results_.push_back(r);
}

void SweepFile::finish() {
  out_->finish();
  std::filesystem::remove(files_.checkpoint());
}

}  // namespace shaker::eos
