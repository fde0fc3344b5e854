// Independent jobs on worker threads (common/job_pool.hpp): every result reaches the
// caller once; a stop that counts results holds however short the jobs are (a sweep told
// to stop after 5 points must not run the rest because they each take a millisecond); a
// job that throws is rethrown and the others are not started.
#include <doctest/doctest.h>

#include <set>
#include <stdexcept>

#include "common/job_pool.hpp"

using shaker::run_jobs;

TEST_CASE("every job's result is handed to the caller once") {
  std::multiset<std::size_t> seen;
  const bool all = run_jobs<std::size_t>(
      500, 2, [](std::size_t k) { return k; }, [&](std::size_t& k) { seen.insert(k); }, [] { return false; });
  CHECK(all);
  REQUIRE(seen.size() == 500);
  for (std::size_t k = 0; k < 500; ++k) CHECK(seen.count(k) == 1);
}

TEST_CASE("a stop after a count of results holds for jobs that take no time") {
  for (const int jobs : {1, 2, 4}) {
    CAPTURE(jobs);
    std::size_t handed = 0;
    const bool all = run_jobs<int>(
        10000, jobs, [](std::size_t) { return 0; }, [&](int&) { ++handed; }, [&] { return handed >= 5; });
    CHECK_FALSE(all);
    // The jobs already running when the fifth result was judged still finish: at most one
    // per other worker.
    CHECK(handed >= 5);
    CHECK(handed <= std::size_t(5 + jobs - 1));
  }
}

TEST_CASE("a job that throws is rethrown and stops the jobs not yet started") {
  for (const int jobs : {1, 2}) {
    CAPTURE(jobs);
    std::size_t handed = 0;
    CHECK_THROWS_WITH_AS(run_jobs<int>(
                             10000, jobs,
                             [](std::size_t k) {
                               if (k == 3) throw std::runtime_error("job 3 failed");
                               return 0;
                             },
                             [&](int&) { ++handed; }, [] { return false; }),
                         "job 3 failed", std::runtime_error);
    if (jobs == 1) {
      // One worker takes the jobs in order: the three before the throw, none after it.
      CHECK(handed == 3);
    } else {
      // The other worker may finish what it took before it saw the throw, but a pool that
      // went on would hand all 9999 other results.
      CHECK(handed < 9999);
    }
  }
}
