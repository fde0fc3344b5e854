#pragma once
// Independent jobs (the points of a sweep, the cells of a diagram) on the local cores:
// `jobs` worker threads, each job serial (the engines' parallel loops run on its worker
// alone), results handed back on the calling thread as they finish.
#include <tbb/task_arena.h>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstddef>
#include <deque>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace shaker {

// Runs compute(0) .. compute(count - 1), handing each result to `done` on the calling
// thread. `stop()` is asked on the calling thread at least every 200 ms and after every
// result it was handed; once it is true no job starts. Returns whether every job ran.
// The first job that throws stops the rest from starting and is rethrown once the running
// ones have finished.
//
// A job starts only once stop() has judged every result before it: a limit that counts
// results (stop after 5 points) must hold however short the jobs are, instead of losing
// the race to workers that take the next jobs before the caller wakes.
template <class Result>
bool run_jobs(std::size_t count, int jobs, const std::function<Result(std::size_t)>& compute,
              const std::function<void(Result&)>& done, const std::function<bool()>& stop) {
  std::mutex m;
  std::condition_variable ready, judged_all;
  std::deque<Result> finished;
  std::size_t produced = 0, judged = 0;  // results pushed; of them, judged by stop()
  std::exception_ptr failure;
  std::atomic<std::size_t> next{0};
  std::atomic<bool> halt{false};
  int running = jobs;
  auto worker = [&] {
    tbb::task_arena serial(1);
    for (;;) {
      {
        std::unique_lock lock(m);
        judged_all.wait(lock, [&] { return halt.load() || judged == produced; });
      }
      if (halt.load()) break;
      const std::size_t k = next.fetch_add(1);
      if (k >= count) break;
      try {
        Result r = serial.execute([&] { return compute(k); });
        std::lock_guard lock(m);
        finished.push_back(std::move(r));
        ++produced;
      } catch (...) {
        std::lock_guard lock(m);
        if (!failure) failure = std::current_exception();
        halt = true;
        judged_all.notify_all();
      }
      ready.notify_one();
    }
    std::lock_guard lock(m);
    --running;
    ready.notify_one();
  };
  std::vector<std::thread> threads;
  for (int j = 0; j < jobs; ++j) threads.emplace_back(worker);
  std::size_t handed = 0;
  {
    std::unique_lock lock(m);
    for (;;) {
      ready.wait_for(lock, std::chrono::milliseconds(200), [&] { return !finished.empty() || running == 0; });
      while (!finished.empty()) {
        Result r = std::move(finished.front());
        finished.pop_front();
        lock.unlock();
        done(r);
        ++handed;
        lock.lock();
      }
      // The lock has been held since the queue emptied: every result produced is handed.
      if (stop()) halt = true;
      judged = produced;
      judged_all.notify_all();
      if (running == 0) break;
    }
  }
  for (auto& t : threads) t.join();
  if (failure) std::rethrow_exception(failure);
  return handed == count;
}

}  // namespace shaker
