#include "core_latency.hpp"

#include <pthread.h>
#include <sched.h>

#include <atomic>
#include <chrono>
#include <thread>

namespace shaker::bench {

namespace {

bool pin_to(int cpu) {
  cpu_set_t set;
  CPU_ZERO(&set);
  CPU_SET(cpu, &set);
  return pthread_setaffinity_np(pthread_self(), sizeof set, &set) == 0;
}

double measure_round_trip_ns() {
  if (std::thread::hardware_concurrency() < 2) return 0;
  // Up to 200000 round trips or 0.2 s, whichever ends first (a partner that shares its
  // core with other work answers once per time slice). -1 ends the partner.
  constexpr int most_rounds = 200000;
  constexpr double budget_seconds = 0.2;
  alignas(64) std::atomic<int> turn{0};
  std::atomic<bool> pinned{true};
  std::thread partner([&] {
    if (!pin_to(1)) pinned.store(false);
    for (int i = 0;; ++i) {
      int seen;
      while ((seen = turn.load(std::memory_order_acquire)) != 2 * i + 1)
        if (seen < 0) return;
      turn.store(2 * i + 2, std::memory_order_release);
    }
  });
  cpu_set_t before;
  const bool had_mask = pthread_getaffinity_np(pthread_self(), sizeof before, &before) == 0;
  if (!pin_to(0)) pinned.store(false);
  const auto start = std::chrono::steady_clock::now();
  auto elapsed = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(); };
  int rounds = 0;
  while (rounds < most_rounds && (rounds % 1024 != 0 || elapsed() < budget_seconds)) {
    turn.store(2 * rounds + 1, std::memory_order_release);
    while (turn.load(std::memory_order_acquire) != 2 * rounds + 2) {
    }
    ++rounds;
  }
  const double seconds = elapsed();
  turn.store(-1, std::memory_order_release);
  partner.join();
  if (had_mask) pthread_setaffinity_np(pthread_self(), sizeof before, &before);  // the benchmark's threads roam again
  return pinned.load() ? 1e9 * seconds / rounds : 0;
}

}  // namespace

// The build line and the JSON machine description both report it: one measurement.
double core_round_trip_ns() {
  static const double round_trip = measure_round_trip_ns();
  return round_trip;
}

}  // namespace shaker::bench
