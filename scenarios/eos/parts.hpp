#pragma once
// A sweep split into parts for a batch job array: part I of K holds every K-th point of
// the sweep from the I-th (q outermost, then n0, then seed), and runs as a sweep of its
// own into "<out stem>-part<I>of<K>.h5". `--merge` then reads the K parts' points into the
// sweep's file and analyses them, running none: the file the whole sweep run in one place
// would have written (its rows in the sweep's order).
#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include "state_point.hpp"
#include "sweep.hpp"

namespace shaker::eos {

struct SweepPart {
  std::size_t index = 0;
  std::size_t parts = 1;
  std::string path;      // the part's file
  std::string identity;  // the sweep's identity with the part's place in it

  // Part `index` of `parts` of the sweep named `identity` on --out `out`.
  SweepPart(std::size_t index, std::size_t parts, const std::string& out, const std::string& identity);
  std::string name() const;  // "part 3 of 8"
  // The part's points of the sweep's `all`.
  std::vector<SweepPoint> points(const std::vector<SweepPoint>& all) const;
  // Whether its file holds its completed points; throws std::invalid_argument when that
  // file belongs to another sweep or another split of this one.
  bool completed() const;
  bool stopped() const;  // a checkpoint to continue from
};

// Checks --parts against the sweep's size before any work: from 1 to the number of points.
void check_parts(long long parts, std::size_t points);

// The results of every point of `all`, in its order, from the completed files of the
// `parts` parts of the sweep named `identity` on `out`; `box_density` is the density of a
// point's box (its disks a whole number), which its result holds as n0. Throws std::invalid_argument,
// naming the first, while a part is missing, stopped, another sweep's, or does not hold
// exactly its points.
std::vector<PointResult> merge_parts(const std::string& out, const std::string& identity, std::size_t parts,
                                     const std::vector<SweepPoint>& all,
                                     const std::function<double(const SweepPoint&)>& box_density);

}  // namespace shaker::eos
