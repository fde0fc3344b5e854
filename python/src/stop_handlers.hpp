#pragma once
// The process's handlers of the stop signals (SIGINT, SIGTERM, SIGXFSZ) while shaker's
// code runs inside Python: the scenes' own (a stop with a checkpoint) for the lifetime of
// this object, then Python's again.
#include <signal.h>

#include <array>

#include "common/run_scene.hpp"

namespace shaker::python {

class StopHandlers {
 public:
  StopHandlers() {
    for (std::size_t k = 0; k < signals.size(); ++k) sigaction(signals[k], nullptr, &saved_[k]);
    stop_signals.store(0);
    install_stop_handlers();
  }
  ~StopHandlers() {
    for (std::size_t k = 0; k < signals.size(); ++k) sigaction(signals[k], &saved_[k], nullptr);
  }
  // Whether a signal came; the count is cleared for the next advance.
  bool signalled() { return stop_signals.exchange(0) > 0; }

 private:
  static constexpr std::array<int, 3> signals{SIGINT, SIGTERM, SIGXFSZ};
  std::array<struct sigaction, 3> saved_{};
};

}  // namespace shaker::python
