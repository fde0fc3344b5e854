#pragma once
// Wall-clock seconds spent in each phase of the step, for the benchmarks.
#include <chrono>

namespace shaker {

// Wall seconds from t0 to now, on the clock the phase timings use.
inline double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// The DEM's step phases in thread-seconds: inside a sweep the threads' busy time per
// phase (sampled) and the time they waited for each other (idle); outside it (list
// builds, exact displacement checks), the wall time times the threads.
struct PhaseTimes {
  double integrate = 0, walls = 0, neighbors = 0, forces = 0, idle = 0;
  double total() const { return integrate + walls + neighbors + forces + idle; }
};

// Adds the lifetime of the scope to `slot`, times `threads` (thread-seconds of a section
// that holds that many threads).
class ScopedTimer {
 public:
  explicit ScopedTimer(double& slot, double threads = 1)
      : slot_(slot), threads_(threads), start_(std::chrono::steady_clock::now()) {}
  ~ScopedTimer() {
    slot_ += threads_ * seconds_since(start_);
  }
  ScopedTimer(const ScopedTimer&) = delete;
  ScopedTimer& operator=(const ScopedTimer&) = delete;

 private:
  double& slot_;
  double threads_;
  std::chrono::steady_clock::time_point start_;
};

}  // namespace shaker
