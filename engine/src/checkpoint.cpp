#include "shaker/io/checkpoint.hpp"

#include <algorithm>
#include <filesystem>

namespace shaker {

void write_particles(hid_t g, const Particles& p) {
  h5::write_array(g, "x", p.x);
  h5::write_array(g, "y", p.y);
  h5::write_array(g, "vx", p.vx);
  h5::write_array(g, "vy", p.vy);
  h5::write_array(g, "fx", p.fx);
  h5::write_array(g, "fy", p.fy);
  h5::write_array(g, "id", p.id);
}
Particles read_particles(hid_t g) {
  Particles p;
  p.x = h5::read_doubles(g, "x");
  p.y = h5::read_doubles(g, "y");
  p.vx = h5::read_doubles(g, "vx");
  p.vy = h5::read_doubles(g, "vy");
  p.fx = h5::read_doubles(g, "fx");
  p.fy = h5::read_doubles(g, "fy");
  p.id = h5::read_uint32s(g, "id");
  return p;
}

void write_ledger(hid_t loc, const Ledger& l) {
  h5::set_attribute(loc, "steps", static_cast<std::int64_t>(l.steps));
  h5::set_attribute(loc, "time", l.time);
  h5::set_attribute(loc, "neighbor_builds", static_cast<std::int64_t>(l.neighbor_builds));
  h5::set_attribute(loc, "contacts_begun", static_cast<std::int64_t>(l.pairs.contacts_begun));
  h5::set_attribute(loc, "dissipated_energy", l.pairs.dissipated_energy);
  h5::set_attribute(loc, "virial_xx_time_integral", l.pairs.virial_xx_time_integral);
  h5::set_attribute(loc, "virial_yy_time_integral", l.pairs.virial_yy_time_integral);
  h5::set_attribute(loc, "bottom_wall_hits", static_cast<std::int64_t>(l.bottom_wall_hits));
  h5::set_attribute(loc, "top_wall_hits", static_cast<std::int64_t>(l.top_wall_hits));
  h5::set_attribute(loc, "bottom_wall_injected", l.bottom_wall_injected);
  h5::set_attribute(loc, "top_wall_injected", l.top_wall_injected);
}

Ledger read_ledger(hid_t loc) {
  Ledger l;
  l.steps = h5::read_int_attribute(loc, "steps");
  l.time = h5::read_double_attribute(loc, "time");
  l.neighbor_builds = h5::read_int_attribute(loc, "neighbor_builds");
  l.pairs.contacts_begun = h5::read_int_attribute(loc, "contacts_begun");
  l.pairs.dissipated_energy = h5::read_double_attribute(loc, "dissipated_energy");
  l.pairs.virial_xx_time_integral = h5::read_double_attribute(loc, "virial_xx_time_integral");
  l.pairs.virial_yy_time_integral = h5::read_double_attribute(loc, "virial_yy_time_integral");
  l.bottom_wall_hits = h5::read_int_attribute(loc, "bottom_wall_hits");
  l.top_wall_hits = h5::read_int_attribute(loc, "top_wall_hits");
  l.bottom_wall_injected = h5::read_double_attribute(loc, "bottom_wall_injected");
  l.top_wall_injected = h5::read_double_attribute(loc, "top_wall_injected");
  return l;
}

void write_engine_state(hid_t e, const EngineState& s) {
  write_particles(e, s.particles);
  h5::write_array(e, "x_ref", s.x_ref);
  h5::write_array(e, "y_ref", s.y_ref);
  h5::write_array(e, "list_offsets", s.list.offsets);
  h5::write_array(e, "list_neighbors", s.list.neighbors);
  h5::set_attribute(e, "list_cutoff", s.list.cutoff);
  h5::write_array(e, "contact_flags", s.contact_flags);
  h5::set_attribute(e, "first_step", static_cast<std::int64_t>(s.first_step));
  h5::set_attribute(e, "displacement_bound", s.displacement_bound);
  h5::Handle l = h5::group(e, "ledger");
  write_ledger(l.get(), s.ledger);
}

EngineState read_dem_state(hid_t e) {
  EngineState s;
  s.particles = read_particles(e);
  s.x_ref = h5::read_doubles(e, "x_ref");
  s.y_ref = h5::read_doubles(e, "y_ref");
  s.list.offsets = h5::read_uint32s(e, "list_offsets");
  s.list.neighbors = h5::read_uint32s(e, "list_neighbors");
  s.list.cutoff = h5::read_double_attribute(e, "list_cutoff");
  s.contact_flags = h5::read_uint8s(e, "contact_flags");
  s.first_step = h5::read_int_attribute(e, "first_step") != 0;
  s.displacement_bound = h5::read_double_attribute(e, "displacement_bound");
  h5::Handle l = h5::group(e, "ledger");
  s.ledger = read_ledger(l.get());
  return s;
}

void write_engine_state(hid_t e, const EdState& s) {
  for (const auto& [name, v] : {std::pair{"x", &s.x}, {"y", &s.y}, {"vx", &s.vx}, {"vy", &s.vy}, {"t", &s.t},
                                {"exit_time", &s.exit_time}, {"last_collision", &s.last_collision}})
    h5::write_array(e, name, *v);
  h5::write_array(e, "id", s.id);
  h5::write_array(e, "stamp", s.stamp);
  h5::write_array(e, "cell", s.cell);
  h5::write_array(e, "bottom_hits", s.bottom_hits);
  std::vector<double> time;
  std::vector<std::uint32_t> i, partner, stamp_i, stamp_partner;
  for (const ed::Event& ev : s.queue) {
    time.push_back(ev.time);
    i.push_back(ev.i);
    partner.push_back(ev.partner);
    stamp_i.push_back(ev.stamp_i);
    stamp_partner.push_back(ev.stamp_partner);
  }
  h5::write_array(e, "event_time", time);
  h5::write_array(e, "event_i", i);
  h5::write_array(e, "event_partner", partner);
  h5::write_array(e, "event_stamp_i", stamp_i);
  h5::write_array(e, "event_stamp_partner", stamp_partner);
  const EdEventCounts& c = s.counts;
  h5::write_array(e, "counts", std::vector<std::uint64_t>{c.events, c.cell_exits, c.grazes, c.made_elastic,
                                                          c.stale_events, c.compactions, s.compact_above,
                                                          s.events_at_mark});
  h5::set_attribute(e, "stall_mark", s.stall_mark);
  h5::Handle l = h5::group(e, "ledger");
  write_ledger(l.get(), s.ledger);
}

EdState read_ed_state(hid_t e) {
  EdState s;
  for (const auto& [name, v] : {std::pair{"x", &s.x}, {"y", &s.y}, {"vx", &s.vx}, {"vy", &s.vy}, {"t", &s.t},
                                {"exit_time", &s.exit_time}, {"last_collision", &s.last_collision}})
    *v = h5::read_doubles(e, name);
  s.id = h5::read_uint32s(e, "id");
  s.stamp = h5::read_uint32s(e, "stamp");
  s.cell = h5::read_uint32s(e, "cell");
  s.bottom_hits = h5::read_uint64s(e, "bottom_hits");
  const auto time = h5::read_doubles(e, "event_time");
  const auto i = h5::read_uint32s(e, "event_i"), partner = h5::read_uint32s(e, "event_partner");
  const auto stamp_i = h5::read_uint32s(e, "event_stamp_i"), stamp_partner = h5::read_uint32s(e, "event_stamp_partner");
  for (std::size_t k = 0; k < time.size(); ++k) s.queue.push_back({time[k], i[k], partner[k], stamp_i[k], stamp_partner[k]});
  const auto c = h5::read_uint64s(e, "counts");
  if (c.size() != 8) throw std::runtime_error("checkpoint: event-driven counters are incomplete");
  s.counts = {c[0], c[1], c[2], c[3], c[4], c[5]};
  s.compact_above = c[6];
  s.events_at_mark = c[7];
  s.stall_mark = h5::read_double_attribute(e, "stall_mark");
  h5::Handle l = h5::group(e, "ledger");
  s.ledger = read_ledger(l.get());
  return s;
}

void write_checkpoint(const std::string& path, const std::string& config,
                      const std::map<std::string, std::size_t>& output_rows,
                      const std::function<void(hid_t)>& save_state) {
  const std::string tmp = path + ".tmp";
  std::filesystem::remove(tmp);
  {
    const h5::File f = h5::File::create(tmp);
    h5::Handle root = h5::group(f.id(), "/");
    h5::set_attribute(root.get(), "config", config);
    h5::Handle rows = h5::group(f.id(), "/output_rows");
    for (const auto& [name, n] : output_rows) {
      std::string key = name;
      std::replace(key.begin(), key.end(), '/', '|');
      h5::set_attribute(rows.get(), key, static_cast<std::int64_t>(n));
    }
    save_state(f.id());
    f.flush();
  }
  std::filesystem::rename(tmp, path);
}

std::string read_checkpoint_config(const std::string& path) {
  const h5::File f = h5::File::open_read(path);
  h5::Handle root = h5::group(f.id(), "/");
  return h5::read_string_attribute(root.get(), "config");
}

LoadedCheckpoint read_checkpoint(const std::string& path) {
  LoadedCheckpoint r{h5::File::open_read(path), {}, {}};
  const hid_t f = r.file.id();
  h5::Handle root = h5::group(f, "/");
  r.config = h5::read_string_attribute(root.get(), "config");
  h5::Handle rows = h5::group(f, "/output_rows");
  const int count = H5Aget_num_attrs(rows.get());
  for (int k = 0; k < count; ++k) {
    char name[512];
    h5::Handle a(H5Aopen_by_idx(rows.get(), ".", H5_INDEX_NAME, H5_ITER_INC, k, H5P_DEFAULT, H5P_DEFAULT));
    H5Aget_name(a.get(), sizeof name, name);
    std::string key = name;
    const auto n = h5::read_int_attribute(rows.get(), key);
    std::replace(key.begin(), key.end(), '|', '/');
    r.output_rows[key] = static_cast<std::size_t>(n);
  }
  return r;
}

}  // namespace shaker
