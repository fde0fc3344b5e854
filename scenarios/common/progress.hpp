#pragma once
// Progress on stderr: a refreshed line on a terminal, a plain line every few seconds
// otherwise (logs of batch jobs stay short).
#include <chrono>
#include <cstdint>

namespace shaker {

class Progress {
 public:
  // A run from simulated time t_start (a resumed run's checkpoint) to t_end; `work_name`:
  // what update()'s work, counted since t_start, is (e.g. "particle-steps"), shown as a
  // rate. The ETA is from the pace since t_start: this process's.
  Progress(double t_start, double t_end, const char* work_name, bool quiet);
  void update(double t, double work, std::uint64_t collisions);
  void done();
  double elapsed() const;

 private:
  using Clock = std::chrono::steady_clock;
  double t_start_, t_end_;
  const char* work_name_;
  bool quiet_, terminal_;
  Clock::time_point start_, last_;
};

}  // namespace shaker
