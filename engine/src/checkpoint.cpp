#include "shaker/io/checkpoint.hpp"

#include <algorithm>
#include <filesystem>

namespace shaker {

namespace {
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
}  // namespace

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

void write_checkpoint(const std::string& path, const CheckpointContent& c,
                      const std::function<void(hid_t)>& save_observers) {
  const std::string tmp = path + ".tmp";
  std::filesystem::remove(tmp);
  {
    const h5::File f = h5::File::create(tmp);
    h5::Handle root = h5::group(f.id(), "/");
    h5::set_attribute(root.get(), "config", c.config);
    h5::Handle e = h5::group(f.id(), "/engine");
    write_particles(e.get(), c.engine.particles);
    h5::write_array(e.get(), "x_ref", c.engine.x_ref);
    h5::write_array(e.get(), "y_ref", c.engine.y_ref);
    h5::write_array(e.get(), "list_offsets", c.engine.list.offsets);
    h5::write_array(e.get(), "list_neighbors", c.engine.list.neighbors);
    h5::set_attribute(e.get(), "list_cutoff", c.engine.list.cutoff);
    h5::write_array(e.get(), "contact_flags", c.engine.contact_flags);
    h5::set_attribute(e.get(), "first_step", static_cast<std::int64_t>(c.engine.first_step));
    h5::Handle l = h5::group(f.id(), "/engine/ledger");
    write_ledger(l.get(), c.engine.ledger);
    h5::Handle rows = h5::group(f.id(), "/output_rows");
    for (const auto& [name, n] : c.output_rows) {
      std::string key = name;
      std::replace(key.begin(), key.end(), '/', '|');
      h5::set_attribute(rows.get(), key, static_cast<std::int64_t>(n));
    }
    save_observers(f.id());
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
  LoadedCheckpoint r{h5::File::open_read(path), {}};
  const hid_t f = r.file.id();
  h5::Handle root = h5::group(f, "/");
  r.content.config = h5::read_string_attribute(root.get(), "config");
  h5::Handle e = h5::group(f, "/engine");
  EngineState& s = r.content.engine;
  s.particles = read_particles(e.get());
  s.x_ref = h5::read_doubles(e.get(), "x_ref");
  s.y_ref = h5::read_doubles(e.get(), "y_ref");
  s.list.offsets = h5::read_uint32s(e.get(), "list_offsets");
  s.list.neighbors = h5::read_uint32s(e.get(), "list_neighbors");
  s.list.cutoff = h5::read_double_attribute(e.get(), "list_cutoff");
  s.contact_flags = h5::read_uint8s(e.get(), "contact_flags");
  s.first_step = h5::read_int_attribute(e.get(), "first_step") != 0;
  h5::Handle l = h5::group(f, "/engine/ledger");
  s.ledger = read_ledger(l.get());
  h5::Handle rows = h5::group(f, "/output_rows");
  const int count = H5Aget_num_attrs(rows.get());
  for (int k = 0; k < count; ++k) {
    char name[512];
    h5::Handle a(H5Aopen_by_idx(rows.get(), ".", H5_INDEX_NAME, H5_ITER_INC, k, H5P_DEFAULT, H5P_DEFAULT));
    H5Aget_name(a.get(), sizeof name, name);
    std::string key = name;
    const auto n = h5::read_int_attribute(rows.get(), key);
    std::replace(key.begin(), key.end(), '|', '/');
    r.content.output_rows[key] = static_cast<std::size_t>(n);
  }
  return r;
}

}  // namespace shaker
