#include "progress.hpp"

#include <cstdio>
#include <unistd.h>

namespace shaker {

Progress::Progress(double t_start, double t_end, const char* work_name, bool quiet)
    : t_start_(t_start),
      t_end_(t_end), work_name_(work_name), quiet_(quiet), terminal_(isatty(STDERR_FILENO)), start_(Clock::now()),
      last_(start_) {}

double Progress::elapsed() const { return std::chrono::duration<double>(Clock::now() - start_).count(); }

void Progress::update(double t, double work, std::uint64_t collisions) {
  if (quiet_) return;
  const auto now = Clock::now();
  const double since = std::chrono::duration<double>(now - last_).count();
  if (since < (terminal_ ? 0.5 : 10.0)) return;
  last_ = now;
  const double wall = elapsed();
  const double fraction = t / t_end_;
  const double eta = t > t_start_ ? wall * (t_end_ - t) / (t - t_start_) : 0;
  std::fprintf(stderr, "%st = %.6g / %.6g (%.1f%%)  ETA %.0f s  %.3g %s/s  %.3g collisions/s%s",
               terminal_ ? "\r" : "", t, t_end_, 100 * fraction, eta, work / wall, work_name_, collisions / wall,
               terminal_ ? "   " : "\n");
  std::fflush(stderr);
}

void Progress::done() {
  if (!quiet_ && terminal_) std::fprintf(stderr, "\n");
}

}  // namespace shaker
