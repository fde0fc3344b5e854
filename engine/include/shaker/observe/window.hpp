#pragma once
// The measurement window of a run: the ledger when it opened (t = t_equil).
#include <optional>

#include "shaker/io/checkpoint.hpp"
#include "shaker/io/h5_file.hpp"
#include "shaker/sim/ledger.hpp"

namespace shaker {

class MeasurementWindow {
 public:
  void open_if_due(const Ledger& now, bool in_window) {
    if (in_window && !start_) start_ = now;
  }
  bool open() const { return start_.has_value(); }
  const Ledger& start() const { return *start_; }
  double elapsed(const Ledger& now) const { return start_ ? now.time - start_->time : 0.0; }

  void save(hid_t g) const {
    if (!start_) return;
    h5::Handle w = h5::group(g, "window");
    write_ledger(w.get(), *start_);
  }
  void load(hid_t g) {
    start_.reset();
    if (h5::exists(g, "window")) {
      h5::Handle w = h5::open_group(g, "window");
      start_ = read_checked(w.get(), [&] { return read_ledger(w.get()); });
    }
  }

 private:
  std::optional<Ledger> start_;
};

}  // namespace shaker
