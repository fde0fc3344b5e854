#pragma once
// An equation-of-state sweep: every (q, n0, seed) of the lists is an independent state
// point, run serially; `jobs` of them at a time on the local cores. The points' results go
// into one HDF5 file as they finish (rows of /points/*), so an interrupted sweep continues
// with --resume from the points it has.
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "common/scene_options.hpp"
#include "shaker/io/run_output.hpp"
#include "state_point.hpp"

namespace shaker::eos {

struct SweepPoint {
  double n0 = 0, q = 0;
  std::uint64_t seed = 0;
};

// Every point of the lists, q outermost, then n0, then seed.
std::vector<SweepPoint> sweep_points(const std::vector<double>& q, const std::vector<double>& n0,
                                     std::uint64_t first_seed, int seeds);

// The box options of one point: `base` with its density, dissipation and seed.
SceneOptions point_options(const SceneOptions& base, const SweepPoint& p);

// Appends a point's result as one row of /points/*.
void append_result(RunOutput& out, const PointResult& r);
// The results already in `out` (a resumed sweep's), or the first `rows` of a sweep's file.
std::vector<PointResult> read_results(const RunOutput& out);
std::vector<PointResult> read_results(hid_t file, std::size_t rows);
// The rows of a sweep's file. Throws std::invalid_argument where its columns differ in
// length (a sweep killed while writing a row: its checkpoint knows which rows count).
std::size_t complete_rows(hid_t file);

// A result as one message of doubles between ranks, and back: the bits are kept.
std::vector<double> pack_result(const PointResult& r);
PointResult unpack_result(const std::vector<double>& packed);

// Runs `todo` with `jobs` workers, handing each result to `done` on the calling thread as
// it arrives. `stop()` is asked on the calling thread at least every 200 ms; once it is
// true no point starts. Returns whether every point ran. The first point that throws
// stops the sweep and is rethrown.
bool run_points(const SceneOptions& base, const PointPlan& plan, const std::vector<SweepPoint>& todo, int jobs,
                const std::function<void(const PointResult&)>& done, const std::function<bool()>& stop);

}  // namespace shaker::eos
