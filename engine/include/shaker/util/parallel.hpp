#pragma once
// The one place where loops over particles become parallel.
//
// Every loop splits [0, n) into blocks whose boundaries depend on n and the grain only
// (tbb::simple_partitioner), never on the number of threads, and sums are combined in a
// fixed tree (tbb::parallel_deterministic_reduce). Together with -ffp-contract=off this
// makes every trajectory bitwise identical for any thread count, including 1, which is the
// serial path used for debugging.
#include <cstddef>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_reduce.h>

namespace shaker {

inline constexpr std::size_t default_grain = 4096;

// body(begin, end) for consecutive blocks of [0, n).
template <class Body>
void for_each_block(std::size_t n, const Body& body, std::size_t grain = default_grain) {
  if (n == 0) return;
  tbb::parallel_for(
      tbb::blocked_range<std::size_t>(0, n, grain),
      [&](const tbb::blocked_range<std::size_t>& r) { body(r.begin(), r.end()); },
      tbb::simple_partitioner());
}

// acc = body(begin, end, acc) per block, blocks joined with join(a, b) in a fixed order.
template <class T, class Body, class Join>
T reduce_blocks(std::size_t n, T identity, const Body& body, const Join& join,
                std::size_t grain = default_grain) {
  if (n == 0) return identity;
  return tbb::parallel_deterministic_reduce(
      tbb::blocked_range<std::size_t>(0, n, grain), identity,
      [&](const tbb::blocked_range<std::size_t>& r, T acc) { return body(r.begin(), r.end(), acc); },
      join, tbb::simple_partitioner());
}

}  // namespace shaker
