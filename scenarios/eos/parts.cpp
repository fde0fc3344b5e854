#include "parts.hpp"

#include <filesystem>
#include <map>
#include <stdexcept>
#include <tuple>

#include "common/array_task.hpp"
#include "common/scene_options.hpp"
#include "shaker/io/h5_file.hpp"
#include "shaker/io/run_files.hpp"

namespace shaker::eos {

SweepPart::SweepPart(std::size_t index_, std::size_t parts_, const std::string& out, const std::string& sweep)
    : index(index_),
      parts(parts_),
      path(tagged_path(RunFiles::resolve(out), "part" + std::to_string(index_) + "of" + std::to_string(parts_))),
      identity(sweep + " part=" + std::to_string(index_) + "/" + std::to_string(parts_)) {}

std::string SweepPart::name() const { return "part " + std::to_string(index) + " of " + std::to_string(parts); }

std::vector<SweepPoint> SweepPart::points(const std::vector<SweepPoint>& all) const {
  std::vector<SweepPoint> mine;
  for (std::size_t k = index; k < all.size(); k += parts) mine.push_back(all[k]);
  return mine;
}

bool SweepPart::completed() const {
  if (!std::filesystem::exists(path)) return false;
  const h5::File f = h5::File::open_read(path);
  const std::string config = h5::has_attribute(f.id(), "config") ? h5::read_string_attribute(f.id(), "config") : "";
  if (config != identity)
    throw std::invalid_argument(path + " is not " + name() + " of this sweep: " +
                                (config.empty() ? std::string("it holds no sweep") : "it is " + config) +
                                "; this one is " + identity);
  return true;
}

bool SweepPart::stopped() const { return std::filesystem::exists(path + ".checkpoint"); }

void check_parts(long long parts, std::size_t points) {
  if (parts < 1 || static_cast<unsigned long long>(parts) > points)
    throw std::invalid_argument("--parts " + std::to_string(parts) + " must be from 1 to the sweep's " +
                                std::to_string(points) + " points");
}

std::vector<PointResult> merge_parts(const std::string& out, const std::string& identity, std::size_t parts,
                                     const std::vector<SweepPoint>& all,
                                     const std::function<double(const SweepPoint&)>& box_density) {
  std::vector<PointResult> merged(all.size());
  for (std::size_t i = 0; i < parts; ++i) {
    const SweepPart part(i, parts, out, identity);
    if (!part.completed())
      throw std::invalid_argument("--merge: " + part.name() + " (" + part.path + ") " +
                                  (part.stopped() ? "stopped at its checkpoint: run its task again to complete it"
                                                  : "is missing: run its task first"));
    const h5::File f = h5::File::open_read(part.path);
    // A part's rows come in the order its points finished: found by the point they measured.
    std::map<std::tuple<double, double, std::uint64_t>, PointResult> rows;
    for (const PointResult& r : read_results(f.id(), complete_rows(f.id())))
      if (!rows.emplace(std::tuple{r.q, r.n0, r.seed}, r).second)
        throw std::invalid_argument("--merge: " + part.path + " holds the point q " + format_number(r.q) + ", n0 " +
                                    format_number(r.n0) + ", seed " + std::to_string(r.seed) + " twice");
    const std::vector<SweepPoint> mine = part.points(all);
    if (rows.size() != mine.size())
      throw std::invalid_argument("--merge: " + part.path + " holds " + std::to_string(rows.size()) + " points; " +
                                  part.name() + " has " + std::to_string(mine.size()));
    for (std::size_t k = i; k < all.size(); k += parts) {
      const auto it = rows.find(std::tuple{all[k].q, box_density(all[k]), all[k].seed});
      if (it == rows.end())
        throw std::invalid_argument("--merge: " + part.path + " lacks its point q " + format_number(all[k].q) +
                                    ", n0 " + format_number(all[k].n0) + ", seed " + std::to_string(all[k].seed));
      merged[k] = it->second;
    }
  }
  return merged;
}

}  // namespace shaker::eos
