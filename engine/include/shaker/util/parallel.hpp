#pragma once
// The one place where loops over particles become parallel.
//
// Every loop splits [0, n) into fixed blocks of `grain` elements, whose boundaries depend
// on n and the grain only, never on the number of threads. Reductions compute one partial
// result per block and join the partials in block order on the calling thread. With
// -ffp-contract=off this makes every trajectory bitwise identical for any thread count.
// The one exception, reduce_any_split, is for loops whose result cannot depend on the
// split (elementwise updates with an exact join), and lets TBB choose the chunks.
// Loops shorter than `serial_below` run the same blocks on the calling thread: for small
// systems waking the workers costs more than the loop (one body, serial or parallel).
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <thread>
#include <tuple>
#include <vector>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/global_control.h>
#include <tbb/parallel_reduce.h>
#include <tbb/partitioner.h>
#include <tbb/task_arena.h>

#include "shaker/util/tsan.hpp"

namespace shaker {

inline constexpr std::size_t default_grain = 1024;
inline constexpr std::size_t serial_below = 8192;

namespace detail {
// Parallel regions started in this process, for the benchmarks' count of synchronisations
// per step (each region is a fork and a join). One relaxed increment on the calling
// thread per region, against the region's microseconds.
inline std::atomic<std::uint64_t> regions_started{0};
inline void count_region() { regions_started.fetch_add(1, std::memory_order_relaxed); }

// The simple partitioner hands out blocks as threads come free; the static one gives each
// thread the same contiguous share at every call.
template <class BlockBody, class Partitioner = tbb::simple_partitioner>
void for_blocks(std::size_t blocks, bool serial, const BlockBody& body, Partitioner partitioner = {}) {
  if (serial || blocks == 1) {
    for (std::size_t k = 0; k < blocks; ++k) body(k);
    return;
  }
  count_region();
  tsan::LoopEdges edges;
  edges.before_loop();
  tbb::parallel_for(
      tbb::blocked_range<std::size_t>(0, blocks, 1),
      [&](const tbb::blocked_range<std::size_t>& r) {
        const auto task = tsan::read_task_fields([&] { return std::tuple(r.begin(), r.end(), &body, &edges); });
        std::get<3>(task)->block_begins();
        for (std::size_t k = std::get<0>(task); k < std::get<1>(task); ++k) (*std::get<2>(task))(k);
        std::get<3>(task)->block_ends();
      },
      partitioner);
  edges.after_loop();
}
}  // namespace detail

// body(begin, end) for consecutive blocks of [0, n).
template <class Body>
void for_each_block(std::size_t n, const Body& body, std::size_t grain = default_grain,
                    std::size_t serial_limit = serial_below) {
  if (n == 0) return;
  const std::size_t blocks = (n + grain - 1) / grain;
  detail::for_blocks(blocks, n < serial_limit, [&](std::size_t k) { body(k * grain, std::min(n, (k + 1) * grain)); });
}

// The parallel regions this process has started (loops run serially are not counted).
inline std::uint64_t parallel_regions_started() {
  return detail::regions_started.load(std::memory_order_relaxed);
}

// The threads a parallel loop started here may use.
inline std::size_t available_threads() {
  const auto arena = static_cast<std::size_t>(tbb::this_task_arena::max_concurrency());
  return std::min(arena, tbb::global_control::active_value(tbb::global_control::max_allowed_parallelism));
}

// Spins until done() holds, for a wait of microseconds on work another thread is running:
// a thread that blocks instead took ~25 us to wake on a virtual machine. Gives the core
// away after ~20 us (another thread may need it) and gives up after ~200 us, where
// sleeping costs little against the wait. True if done() held.
template <class Done>
bool spin_until(const Done& done) {
  using Clock = std::chrono::steady_clock;
  if (done()) return true;
  const Clock::time_point start = Clock::now();
  for (std::uint32_t spins = 1;; ++spins) {
    if (done()) return true;
    if (spins % 64 == 0) {
      const double waited = std::chrono::duration<double>(Clock::now() - start).count();
      if (waited > 200e-6) return false;
      if (waited > 20e-6) std::this_thread::yield();
    }
#if defined(__x86_64__) || defined(__i386__)
    __builtin_ia32_pause();
#endif
  }
}

// body(k) for k in [0, tasks), one task each, spread over the threads so that task k runs
// on the same thread from one call to the next (TBB's static partitioner keeps that
// affinity): for work that should stay in one core's cache across calls.
//
// Each task, once done, waits (spin_until) for the tasks then running on other threads,
// so that the region ends with its last task: a thread left in TBB's join goes to sleep
// after a few microseconds, and its wake-up cost ~26 us of a 420 us DEM step at
// N = 153600 on two threads. Only tasks already started are waited for: one not started
// may be this thread's next. (The wait counts tasks, so one started later that ends first
// can end it early; TBB's join still waits for every task.)
template <class Body>
void for_each_task(std::size_t tasks, const Body& body) {
  std::atomic<std::size_t> started{0}, finished{0};
  detail::for_blocks(
      tasks, false,
      [&](std::size_t k) {
        started.fetch_add(1, std::memory_order_acq_rel);
        body(k);
        const std::size_t running = started.load(std::memory_order_acquire);
        finished.fetch_add(1, std::memory_order_acq_rel);
        spin_until([&] { return finished.load(std::memory_order_acquire) >= running; });
      },
      tbb::static_partitioner());
}

// acc_k = body(begin, end, identity) per block; returns join(...join(join(identity, acc_0), acc_1)..., acc_last).
template <class T, class Body, class Join>
T reduce_blocks(std::size_t n, T identity, const Body& body, const Join& join, std::size_t grain = default_grain,
                std::size_t serial_limit = serial_below) {
  if (n == 0) return identity;
  const std::size_t blocks = (n + grain - 1) / grain;
  std::vector<T> partial(blocks, identity);
  detail::for_blocks(blocks, n < serial_limit, [&](std::size_t k) {
    partial[k] = body(k * grain, std::min(n, (k + 1) * grain), identity);
  });
  T total = identity;
  for (const T& p : partial) total = join(total, p);
  return total;
}

// For bodies whose result does not depend on where [0, n) is split: elementwise updates
// with an exact, order-free join (a maximum, an or). TBB then chooses the chunks, so a
// short loop costs as few tasks as there are threads rather than one per fixed block.
template <class T, class Body, class Join>
T reduce_any_split(std::size_t n, T identity, const Body& body, const Join& join,
                   std::size_t serial_limit = serial_below) {
  if (n < serial_limit) return body(0, n, identity);
  detail::count_region();
  tsan::LoopEdges edges;
  edges.before_loop();
  const T total = tbb::parallel_reduce(
      tbb::blocked_range<std::size_t>(0, n, default_grain), identity,
      [&](const tbb::blocked_range<std::size_t>& r, T acc) {
        const auto task = tsan::read_task_fields([&] { return std::tuple(r.begin(), r.end(), &body, &edges); });
        std::get<3>(task)->block_begins();
        acc = (*std::get<2>(task))(std::get<0>(task), std::get<1>(task), acc);
        std::get<3>(task)->block_ends();
        return acc;
      },
      [&](T a, T b) {
        const auto task = tsan::read_task_fields([&] { return std::tuple(&join, &edges); });
        std::get<1>(task)->block_begins();
        const T joined = (*std::get<0>(task))(a, b);
        std::get<1>(task)->block_ends();
        return joined;
      },
      tbb::auto_partitioner());
  edges.after_loop();
  return total;
}

}  // namespace shaker
