#pragma once
// Progress on stderr: a refreshed line on a terminal, a plain line every few seconds
// otherwise (logs of batch jobs stay short).
#include <chrono>
#include <cstdint>

namespace shaker {

class Progress {
 public:
  Progress(double t_end, std::size_t particles, bool quiet);
  void update(double t, std::uint64_t steps, std::uint64_t collisions);
  void done();
  double elapsed() const;

 private:
  using Clock = std::chrono::steady_clock;
  double t_end_;
  std::size_t n_;
  bool quiet_, terminal_;
  Clock::time_point start_, last_;
};

}  // namespace shaker
