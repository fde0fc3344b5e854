#include "shaker/init/state_file.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <numeric>
#include <stdexcept>
#include <vector>

#include "shaker/io/h5_file.hpp"
#include "shaker/io/snapshot_groups.hpp"
#include "shaker/util/number_text.hpp"

namespace shaker {

namespace {

std::string num(double v) { return shortest_text(v); }

h5::File open_state(const std::string& path) {
  if (!std::filesystem::is_regular_file(path)) throw std::invalid_argument(path + " is not a file");
  try {
    return h5::File::open_read(path);
  } catch (const std::exception&) {
    throw std::invalid_argument(path + " is not an HDF5 file that can be read");
  }
}

// Where the disks are: the file's root when it holds them, else the last of a run's
// snapshots.
std::string state_group(const h5::File& file, const std::string& path) {
  if (h5::exists(file.id(), "x")) return "/";
  const std::size_t snapshots = snapshots_from(file.id(), 0);
  if (snapshots == 0)
    throw std::invalid_argument(path + " holds no state: neither datasets x, y, vx, vy at its root nor a particle "
                                       "snapshot (/snapshots, written with --snapshot-every)");
  return snapshot_path(snapshots - 1);
}

std::string where(const std::string& path, const std::string& group) {
  return group == "/" ? path : path + ":" + group;
}

}  // namespace

std::size_t state_file_count(const std::string& path) {
  const h5::File file = open_state(path);
  const std::string group = state_group(file, path);
  try {
    const h5::Handle g = h5::open_group(file.id(), group);
    return h5::length(g.get(), "x");
  } catch (const std::exception& e) {
    throw std::invalid_argument(where(path, group) + ": " + e.what());
  }
}

Particles read_state_file(const std::string& path) {
  const h5::File file = open_state(path);
  const std::string group = state_group(file, path);
  Particles read;
  try {
    const h5::Handle g = h5::open_group(file.id(), group);
    const std::size_t n = h5::length(g.get(), "x");
    read.resize(n);
    read.x = h5::read_doubles(g.get(), "x", n);
    read.y = h5::read_doubles(g.get(), "y", n);
    read.vx = h5::read_doubles(g.get(), "vx", n);
    read.vy = h5::read_doubles(g.get(), "vy", n);
    if (h5::exists(g.get(), "id")) read.id = h5::read_uint32s(g.get(), "id", n);
  } catch (const std::exception& e) {
    throw std::invalid_argument(where(path, group) + ": " + e.what());
  }
  // By id: the digest and the random numbers of a disk are keyed by it.
  const std::size_t n = read.size();
  std::vector<std::uint32_t> order(n, std::uint32_t(-1));
  for (std::size_t k = 0; k < n; ++k) {
    const std::uint32_t id = read.id[k];
    if (id >= n || order[id] != std::uint32_t(-1))
      throw std::invalid_argument(where(path, group) + ": id[" + std::to_string(k) + "] = " + std::to_string(id) +
                                  (id >= n ? " is not below the " + std::to_string(n) + " disks"
                                           : " repeats id[" + std::to_string(order[id]) + "]"));
    order[id] = static_cast<std::uint32_t>(k);
  }
  read.permute(order);
  return read;
}

void write_state_file(const std::string& path, const Particles& p) {
  h5::File file = h5::File::create(path);
  h5::write_array(file.id(), "x", p.x);
  h5::write_array(file.id(), "y", p.y);
  h5::write_array(file.id(), "vx", p.vx);
  h5::write_array(file.id(), "vy", p.vy);
  h5::write_array(file.id(), "id", p.id);
  file.close();
}

std::string starting_state_problem(Particles& p, const Box& box, double max_overlap) {
  constexpr double round_off = 1e-6;
  const std::size_t n = p.size();
  const std::pair<const char*, std::vector<double>*> arrays[] = {{"x", &p.x}, {"y", &p.y}, {"vx", &p.vx}, {"vy", &p.vy}};
  for (const auto& [name, values] : arrays)
    for (std::size_t i = 0; i < n; ++i)
      if (!std::isfinite((*values)[i]))
        return std::string("disk ") + std::to_string(p.id[i]) + ": " + name + " = " + num((*values)[i]) +
               " is not finite";
  for (std::size_t i = 0; i < n; ++i) {
    p.x[i] = box.wrap_x(p.x[i]);
    p.y[i] = box.wrap_y(p.y[i]);
    if (!box.periodic_y && !(p.y[i] >= 0.5 - round_off && p.y[i] <= box.ly - 0.5 + round_off))
      return "disk " + std::to_string(p.id[i]) + " at y = " + num(p.y[i]) + " is through a wall (a centre is in [0.5, " +
             num(box.ly - 0.5) + "])";
  }
  // The pairs closer than a diameter, from a grid of cells a diameter wide at least.
  const auto columns = static_cast<std::size_t>(std::max(1.0, std::floor(box.lx)));
  const auto rows = static_cast<std::size_t>(std::max(1.0, std::floor(box.ly)));
  const auto cell_of = [&](std::size_t i) {
    const auto cx = std::min(columns - 1, static_cast<std::size_t>(p.x[i] / box.lx * double(columns)));
    const auto cy = std::min(rows - 1, static_cast<std::size_t>(std::max(0.0, p.y[i] / box.ly * double(rows))));
    return cy * columns + cx;
  };
  std::vector<std::size_t> start(columns * rows + 1, 0);
  for (std::size_t i = 0; i < n; ++i) ++start[cell_of(i) + 1];
  std::partial_sum(start.begin(), start.end(), start.begin());
  std::vector<std::uint32_t> members(n);
  std::vector<std::size_t> fill(start.begin(), start.end() - 1);
  for (std::size_t i = 0; i < n; ++i) members[fill[cell_of(i)]++] = static_cast<std::uint32_t>(i);

  const double closest = 1 - std::max(max_overlap, round_off);
  // The cells next to `c` along an axis of `count` cells, each once however few the cells.
  const auto near = [](std::size_t c, std::size_t count, bool periodic, std::size_t (&out)[3]) {
    std::size_t k = 0;
    for (const int step : {-1, 0, 1}) {
      const bool past = (step < 0 && c == 0) || (step > 0 && c + 1 == count);
      if (past && !periodic) continue;
      const std::size_t next = (c + count + std::size_t(step + 1) - 1) % count;
      if (std::find(out, out + k, next) == out + k) out[k++] = next;
    }
    return k;
  };
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t c = cell_of(i);
    std::size_t near_x[3], near_y[3];
    const std::size_t nx = near(c % columns, columns, true, near_x), ny = near(c / columns, rows, box.periodic_y, near_y);
    for (std::size_t a = 0; a < ny; ++a)
      for (std::size_t b = 0; b < nx; ++b) {
        const std::size_t cell = near_y[a] * columns + near_x[b];
        for (std::size_t k = start[cell]; k < start[cell + 1]; ++k) {
          const std::uint32_t j = members[k];
          if (j <= i) continue;
          const double d = std::sqrt(box.separation(p.x[i] - p.x[j], p.y[i] - p.y[j]).squared());
          if (d < closest)
            return "disks " + std::to_string(p.id[i]) + " and " + std::to_string(p.id[j]) + " overlap (centres " +
                   num(d) + " apart, closer than " + num(closest) + ")";
        }
      }
  }
  return "";
}

}  // namespace shaker
