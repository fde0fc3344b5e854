#include "sweep.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <stdexcept>
#include <type_traits>

#include "common/job_pool.hpp"
#include "common/run_scene.hpp"

namespace shaker::eos {

namespace {

// The scalar columns of /points, each a field of PointResult. A column added after a
// sweep file was written (`since_format_2`) reads as the field's default from that file.
struct Column {
  const char* name;
  double (*get)(const PointResult&);
  void (*set)(PointResult&, double);
  bool since_format_2 = false;
  bool whole = false;  // a count, a seed or a flag: stored as a double, held as an integer
};
#define SHAKER_WHOLE(field) !std::is_floating_point_v<decltype(PointResult::field)>
#define SHAKER_COLUMN(field) \
  Column { #field, [](const PointResult& r) { return double(r.field); }, [](PointResult& r, double v) { r.field = decltype(r.field)(v); }, false, SHAKER_WHOLE(field) }
#define SHAKER_NEW_COLUMN(field) \
  Column { #field, [](const PointResult& r) { return double(r.field); }, [](PointResult& r, double v) { r.field = decltype(r.field)(v); }, true, SHAKER_WHOLE(field) }
const Column columns[] = {
    SHAKER_COLUMN(n0),          SHAKER_COLUMN(q),
    SHAKER_COLUMN(seed),        SHAKER_COLUMN(disks),
    SHAKER_COLUMN(measured_time), SHAKER_COLUMN(collisions_per_disk),
    SHAKER_COLUMN(temperature), SHAKER_COLUMN(temperature_x),
    SHAKER_COLUMN(temperature_y), SHAKER_COLUMN(pxx),
    SHAKER_COLUMN(pxx_kinetic), SHAKER_COLUMN(pxx_collisional),
    SHAKER_COLUMN(pyy_top),     SHAKER_COLUMN(collision_rate),
    SHAKER_COLUMN(temperature_block_error), SHAKER_COLUMN(pxx_block_error),
    SHAKER_COLUMN(blocks),      SHAKER_COLUMN(drift),
    SHAKER_COLUMN(drift_error), SHAKER_COLUMN(stationary),
    SHAKER_COLUMN(profile_correlation), SHAKER_COLUMN(homogeneous),
    SHAKER_COLUMN(wall_seconds),
    SHAKER_NEW_COLUMN(share_made_elastic), SHAKER_NEW_COLUMN(collapsed),
    SHAKER_NEW_COLUMN(pxx_error_reached),
};
#undef SHAKER_COLUMN
#undef SHAKER_NEW_COLUMN
#undef SHAKER_WHOLE

bool held(hid_t file, const Column& c) { return !c.since_format_2 || h5::exists(file, std::string("/points/") + c.name); }

}  // namespace

std::vector<SweepPoint> sweep_points(const std::vector<double>& q, const std::vector<double>& n0,
                                     std::uint64_t first_seed, int seeds) {
  std::vector<SweepPoint> points;
  for (const double qq : q)
    for (const double n : n0)
      for (int s = 0; s < seeds; ++s) points.push_back({n, qq, first_seed + std::uint64_t(s)});
  return points;
}

SceneOptions point_options(const SceneOptions& base, const SweepPoint& p) {
  SceneOptions o = base;
  o.n.reset();
  o.n0 = p.n0;
  o.q = p.q;
  o.seed = p.seed;
  return o;
}

void append_result(RunOutput& out, const PointResult& r) {
  const auto rows = out.row_counts();
  const auto it = rows.find("/points/n0");
  const std::size_t before = it == rows.end() ? 0 : it->second;
  for (const Column& c : columns) {
    const std::string path = std::string("/points/") + c.name;
    // A sweep begun before this column existed: its earlier rows get the field's default.
    if (c.since_format_2 && before > 0 && !rows.count(path))
      for (std::size_t k = 0; k < before; ++k) out.append(path, c.get(PointResult{}));
    out.append(path, c.get(r));
  }
  out.append_row("/points/density_profile", r.density_profile);
  out.append_row("/points/temperature_profile", r.temperature_profile);
}

std::vector<PointResult> read_results(const RunOutput& out) {
  const auto rows = out.row_counts();
  const auto it = rows.find("/points/n0");
  return read_results(out.file(), it == rows.end() ? 0 : it->second);
}

std::vector<PointResult> read_results(hid_t file, std::size_t n) {
  std::vector<PointResult> results(n);
  if (n == 0) return results;
  for (const Column& c : columns) {
    if (!held(file, c)) continue;
    const std::vector<double> v = h5::read_doubles(file, std::string("/points/") + c.name, n);
    for (std::size_t i = 0; i < n; ++i) {
      // A count, seed or flag must be a whole number its field can hold: converting
      // anything else would be undefined.
      if (c.whole && !(v[i] >= 0 && v[i] <= 9007199254740992.0 && v[i] == std::floor(v[i])))
        throw std::invalid_argument(h5::file_name(file) + ": /points/" + c.name + " row " + std::to_string(i) +
                                    " holds " + format_number(v[i]) + ", not a count: the file is damaged");
      c.set(results[i], v[i]);
    }
  }
  // The height profiles, each point's row (a merge of parts copies them into its file).
  for (auto [name, field] : {std::pair{"/points/density_profile", &PointResult::density_profile},
                             std::pair{"/points/temperature_profile", &PointResult::temperature_profile}}) {
    if (!h5::exists(file, name)) continue;
    const h5::Rows rows = h5::read_double_rows(file, name);
    if (rows.rows < n)
      throw std::invalid_argument(h5::file_name(file) + ": " + name + " has " + std::to_string(rows.rows) +
                                  " rows for " + std::to_string(n) + " points: the file is damaged");
    for (std::size_t i = 0; i < n; ++i)
      results[i].*field = std::vector<double>(rows.values.begin() + std::ptrdiff_t(i * rows.width),
                                              rows.values.begin() + std::ptrdiff_t((i + 1) * rows.width));
  }
  // What the analysis reads: a state point and finite measurements of it.
  for (std::size_t i = 0; i < n; ++i) {
    const PointResult& r = results[i];
    if (!(r.n0 > 0 && std::isfinite(r.n0)) || !(r.q >= 0 && r.q < 0.5) || !std::isfinite(r.pxx) ||
        !std::isfinite(r.temperature))
      throw std::invalid_argument(h5::file_name(file) + ": /points row " + std::to_string(i) + " (n0 " +
                                  format_number(r.n0) + ", q " + format_number(r.q) + ", p_xx " +
                                  format_number(r.pxx) + ", T " + format_number(r.temperature) +
                                  ") is not a measured state point: the file is damaged");
  }
  return results;
}

std::size_t complete_rows(hid_t file) {
  const std::size_t n = h5::length(file, "/points/n0");
  for (const Column& c : columns)
    if (held(file, c) && h5::length(file, std::string("/points/") + c.name) != n)
      throw std::invalid_argument(h5::file_name(file) + ": its columns of /points differ in length (a sweep killed "
                                  "while writing a row); continue it with --resume first");
  return n;
}

std::vector<double> pack_result(const PointResult& r) {
  std::vector<double> packed;
  for (const Column& c : columns) packed.push_back(c.get(r));
  for (const std::vector<double>* profile : {&r.density_profile, &r.temperature_profile}) {
    packed.push_back(static_cast<double>(profile->size()));
    packed.insert(packed.end(), profile->begin(), profile->end());
  }
  return packed;
}

PointResult unpack_result(const std::vector<double>& packed) {
  PointResult r;
  std::size_t at = 0;
  auto take = [&] {
    if (at >= packed.size()) throw std::runtime_error("a point's result arrived cut short");
    return packed[at++];
  };
  for (const Column& c : columns) c.set(r, take());
  for (std::vector<double>* profile : {&r.density_profile, &r.temperature_profile}) {
    const double length = take();
    if (!(length >= 0 && length <= double(packed.size() - at)))
      throw std::runtime_error("a point's result arrived with a bad profile length");
    profile->resize(static_cast<std::size_t>(length));
    for (double& v : *profile) v = take();
  }
  if (at != packed.size()) throw std::runtime_error("a point's result arrived with extra values");
  return r;
}

bool run_points(const SceneOptions& base, const PointPlan& plan, const std::vector<SweepPoint>& todo, int jobs,
                const std::function<void(const PointResult&)>& done, const std::function<bool()>& stop) {
  // A signal gives up the points in flight (a resumed sweep runs them again) rather than
  // waiting for them: a point of a hard case can take far longer than a second.
  try {
    return run_jobs<PointResult>(
        todo.size(), jobs,
        [&](std::size_t k) { return run_state_point(point_options(base, todo[k]), plan, stop_requested); },
        [&](PointResult& r) { done(r); }, stop);
  } catch (const PointAbandoned&) {
    return false;
  }
}

}  // namespace shaker::eos
