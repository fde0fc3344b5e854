#include "shaker/io/checkpoint_formats.hpp"

#include <stdexcept>

#include "shaker/dem/tile_sweep.hpp"
#include "shaker/neighbor/once_within_tiles.hpp"

namespace shaker {

std::int64_t engine_state_format_of(hid_t engine_group) {
  if (!h5::has_attribute(engine_group, "state_format")) return 1;
  const std::int64_t format = h5::read_int_attribute(engine_group, "state_format");
  if (format < 2 || format > engine_state_format)
    throw std::runtime_error("engine state format " + std::to_string(format) + " is not one this build reads (1 to " +
                             std::to_string(engine_state_format) + ")");
  return format;
}

void dem_state_from_format_1(DemState& s) {
  const std::size_t entries = s.list.neighbors.size();
  std::vector<std::uint32_t> kept_from;
  list_once_within_tiles(s.list, TileSweep::disks_per_tile, &kept_from);
  auto keep = [&](auto& values) {
    if (values.size() != entries) return;  // none kept (or a damage the validation names)
    for (std::size_t m = 0; m < kept_from.size(); ++m) values[m] = values[kept_from[m]];
    values.resize(kept_from.size());
  };
  keep(s.contact_flags);
  for (auto& [name, column] : s.contact_history) keep(column);
}

std::vector<std::string> format_1_contact_history(hid_t engine_group) {
  std::vector<std::string> names;
  for (const char* name : {"contact_reach", "contact_damping_scale"})
    if (h5::exists(engine_group, name)) names.emplace_back(name);
  return names;
}

}  // namespace shaker
