#pragma once
// Progress on stderr: a refreshed line on a terminal, a plain line every few seconds
// otherwise (logs of batch jobs stay short).
#include <chrono>
#include <cstdint>

namespace shaker {

class Progress {
 public:
  // `work_name`: what update()'s work counts, shown as a rate (e.g. "particle-steps").
  Progress(double t_end, const char* work_name, bool quiet);
  void update(double t, double work, std::uint64_t collisions);
  void done();
  double elapsed() const;

 private:
  using Clock = std::chrono::steady_clock;
  double t_end_;
  const char* work_name_;
  bool quiet_, terminal_;
  Clock::time_point start_, last_;
};

}  // namespace shaker
