#include "shaker/io/checkpoint.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "shaker/io/checkpoint_formats.hpp"
#include "shaker/io/checkpoint_integrity.hpp"
#include "shaker/io/checkpoint_validation.hpp"
#include "shaker/io/durable_files.hpp"

namespace shaker {

namespace {

bool read_flag(hid_t loc, const std::string& name) {
  const std::int64_t v = h5::read_int_attribute(loc, name);
  if (v != 0 && v != 1)
    throw std::runtime_error("attribute " + name + " = " + std::to_string(v) + " is neither 0 nor 1");
  return v != 0;
}

// The columns of per-contact state a DEM state holds, as its contact_history attribute
// names them (format 1 names none: checkpoint_formats.hpp).
std::vector<std::string> contact_history_names(hid_t e, std::int64_t format) {
  if (format == 1) return format_1_contact_history(e);
  std::vector<std::string> names;
  if (!h5::has_attribute(e, "contact_history")) return names;
  const std::string list = h5::read_string_attribute(e, "contact_history");
  for (std::size_t begin = 0; begin <= list.size();) {
    const std::size_t end = std::min(list.find(',', begin), list.size());
    const std::string name = list.substr(begin, end - begin);
    if (name.empty() || !h5::exists(e, name) || std::count(names.begin(), names.end(), name))
      throw std::runtime_error("attribute contact_history = '" + list + "' names '" + name +
                               "', which is not one dataset of its own");
    names.push_back(name);
    begin = end + 1;
  }
  return names;
}

// HDF5 parses only bytes the integrity header vouched for: the file is checked and read
// into memory in one go, so it cannot change in between.
h5::File open_sealed(const std::string& path) {
  const std::vector<char> bytes = read_sealed_checkpoint(path);
  try {
    return h5::File::open_image(path, bytes);
  } catch (const std::exception& e) {
    throw CheckpointError(CheckpointError::Kind::damaged, path, e.what());
  }
}

}  // namespace

std::uint64_t read_count_attribute(hid_t loc, const std::string& name) {
  const std::int64_t v = h5::read_int_attribute(loc, name);
  if (v < 0) throw std::runtime_error("attribute " + name + " = " + std::to_string(v) + " is negative");
  return static_cast<std::uint64_t>(v);
}

double read_finite_attribute(hid_t loc, const std::string& name) {
  const double v = h5::read_double_attribute(loc, name);
  if (!std::isfinite(v)) throw std::runtime_error("attribute " + name + " = " + std::to_string(v) + " is not finite");
  return v;
}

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
  const std::size_t n = h5::length(g, "x");
  p.x = h5::read_doubles(g, "x", n);
  p.y = h5::read_doubles(g, "y", n);
  p.vx = h5::read_doubles(g, "vx", n);
  p.vy = h5::read_doubles(g, "vy", n);
  p.fx = h5::read_doubles(g, "fx", n);
  p.fy = h5::read_doubles(g, "fy", n);
  p.id = h5::read_uint32s(g, "id", n);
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
  h5::set_attribute(loc, "bottom_wall_impulse", l.bottom_wall_impulse);
  h5::set_attribute(loc, "top_wall_impulse", l.top_wall_impulse);
  h5::set_attribute(loc, "body_force_work", l.body_force_work);
}

Ledger read_ledger(hid_t loc) {
  Ledger l;
  l.steps = read_count_attribute(loc, "steps");
  l.time = h5::read_double_attribute(loc, "time");
  l.neighbor_builds = read_count_attribute(loc, "neighbor_builds");
  l.pairs.contacts_begun = read_count_attribute(loc, "contacts_begun");
  l.pairs.dissipated_energy = h5::read_double_attribute(loc, "dissipated_energy");
  l.pairs.virial_xx_time_integral = h5::read_double_attribute(loc, "virial_xx_time_integral");
  l.pairs.virial_yy_time_integral = h5::read_double_attribute(loc, "virial_yy_time_integral");
  l.bottom_wall_hits = read_count_attribute(loc, "bottom_wall_hits");
  l.top_wall_hits = read_count_attribute(loc, "top_wall_hits");
  l.bottom_wall_injected = h5::read_double_attribute(loc, "bottom_wall_injected");
  l.top_wall_injected = h5::read_double_attribute(loc, "top_wall_injected");
  l.bottom_wall_impulse = h5::read_double_attribute(loc, "bottom_wall_impulse");
  l.top_wall_impulse = h5::read_double_attribute(loc, "top_wall_impulse");
  // Absent from format 1 (checkpoint_formats.hpp), in the engine's ledger and in the
  // observers' windows alike.
  if (h5::has_attribute(loc, "body_force_work")) l.body_force_work = h5::read_double_attribute(loc, "body_force_work");
  if (const std::string problem = ledger_problem(l); !problem.empty()) throw std::runtime_error(problem);
  return l;
}

void write_engine_state(hid_t e, const DemState& s) {
  write_particles(e, s.particles);
  h5::write_array(e, "x_ref", s.x_ref);
  h5::write_array(e, "y_ref", s.y_ref);
  h5::write_array(e, "list_offsets", s.list.offsets);
  h5::write_array(e, "list_neighbors", s.list.neighbors);
  h5::set_attribute(e, "list_cutoff", s.list.cutoff);
  h5::write_array(e, "contact_flags", s.contact_flags);
  h5::set_attribute(e, "state_format", engine_state_format);
  std::string names;
  for (const auto& [name, column] : s.contact_history) {
    h5::write_array(e, name, column);
    names += (names.empty() ? "" : ",") + name;
  }
  if (!names.empty()) h5::set_attribute(e, "contact_history", names);
  h5::set_attribute(e, "first_step", static_cast<std::int64_t>(s.first_step));
  h5::set_attribute(e, "displacement_bound", s.displacement_bound);
  h5::set_attribute(e, "skin", s.skin);
  h5::set_attribute(e, "last_build_step", static_cast<std::int64_t>(s.last_build_step));
  h5::set_attribute(e, "entries_within_base", static_cast<std::int64_t>(s.entries_within_base));
  h5::set_attribute(e, "entries_within_mid", static_cast<std::int64_t>(s.entries_within_mid));
  h5::Handle l = h5::group(e, "ledger");
  write_ledger(l.get(), s.ledger);
}

DemState read_dem_state(hid_t e) {
  std::int64_t format = 0;
  DemState s = read_checked(e, [&] {
    format = engine_state_format_of(e);
    DemState s;
    s.particles = read_particles(e);
    const std::size_t n = s.particles.size();
    s.x_ref = h5::read_doubles(e, "x_ref", n);
    s.y_ref = h5::read_doubles(e, "y_ref", n);
    s.list.offsets = h5::read_uint32s(e, "list_offsets", n + 1);
    s.list.neighbors = h5::read_uint32s(e, "list_neighbors", h5::length(e, "list_neighbors"));
    s.list.cutoff = h5::read_double_attribute(e, "list_cutoff");
    s.contact_flags = h5::read_uint8s(e, "contact_flags", h5::length(e, "contact_flags"));
    for (const std::string& name : contact_history_names(e, format))
      s.contact_history.emplace_back(name, h5::read_doubles(e, name, h5::length(e, name)));
    s.first_step = read_flag(e, "first_step");
    s.displacement_bound = h5::read_double_attribute(e, "displacement_bound");
    // Format 1 may lack the adapted skin's fields (checkpoint_formats.hpp).
    const auto present = [&](const char* name) { return format >= 2 || h5::has_attribute(e, name); };
    if (present("skin")) s.skin = read_finite_attribute(e, "skin");
    if (present("last_build_step")) s.last_build_step = read_count_attribute(e, "last_build_step");
    for (auto [name, count] : {std::pair{"entries_within_base", &s.entries_within_base},
                               {"entries_within_mid", &s.entries_within_mid}})
      if (present(name)) *count = read_count_attribute(e, name);
    h5::Handle l = h5::open_group(e, "ledger");
    s.ledger = read_checked(l.get(), [&] { return read_ledger(l.get()); });
    return s;
  });
  if (const std::string problem = dem_state_problem(s); !problem.empty()) throw damaged_checkpoint(e, problem);
  if (format == 1) dem_state_from_format_1(s);
  return s;
}

DemState read_dem_state(hid_t e, const DemSettings& settings) {
  DemState s = read_dem_state(e);
  if (const std::string problem = dem_state_problem(s, settings); !problem.empty())
    throw damaged_checkpoint(e, problem);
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
  h5::write_array(e, "top_hits", s.top_hits);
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
  h5::write_array(e, "pair_time", s.pair_time);
  h5::write_array(e, "pair_partner", s.pair_partner);
  h5::write_array(e, "pair_stamp", s.pair_stamp);
  const EdEventCounts& c = s.counts;
  // Places 5 and 6 held the counters of a queue that kept every prediction; 0 now.
  h5::write_array(e, "counts", std::vector<std::uint64_t>{c.events, c.cell_exits, c.grazes, c.made_elastic,
                                                          c.stale_events, 0, 0, s.events_at_mark});
  h5::set_attribute(e, "stall_mark", s.stall_mark);
  h5::set_attribute(e, "booked_body_force_work", s.booked_body_force_work);
  h5::set_attribute(e, "state_format", engine_state_format);
  h5::Handle l = h5::group(e, "ledger");
  write_ledger(l.get(), s.ledger);
}

EdState read_ed_state(hid_t e) {
  EdState s = read_checked(e, [&] {
    const std::int64_t format = engine_state_format_of(e);
    EdState s;
    const std::size_t n = h5::length(e, "x");
    for (const auto& [name, v] : {std::pair{"x", &s.x}, {"y", &s.y}, {"vx", &s.vx}, {"vy", &s.vy}, {"t", &s.t},
                                  {"exit_time", &s.exit_time}, {"last_collision", &s.last_collision}})
      *v = h5::read_doubles(e, name, n);
    s.id = h5::read_uint32s(e, "id", n);
    s.stamp = h5::read_uint32s(e, "stamp", n);
    s.cell = h5::read_uint32s(e, "cell", n);
    s.bottom_hits = h5::read_uint64s(e, "bottom_hits", n);
    s.top_hits = h5::read_uint64s(e, "top_hits", n);
    const std::size_t events = h5::length(e, "event_time");
    const auto time = h5::read_doubles(e, "event_time", events);
    const auto i = h5::read_uint32s(e, "event_i", events), partner = h5::read_uint32s(e, "event_partner", events);
    const auto stamp_i = h5::read_uint32s(e, "event_stamp_i", events);
    const auto stamp_partner = h5::read_uint32s(e, "event_stamp_partner", events);
    s.queue.reserve(events);
    for (std::size_t k = 0; k < events; ++k)
      s.queue.push_back({time[k], i[k], partner[k], stamp_i[k], stamp_partner[k]});
    // Format 1 may lack the predicted contacts and gravity's booked work (checkpoint_formats.hpp).
    if (format >= 2 || h5::exists(e, "pair_time")) {
      s.pair_time = h5::read_doubles(e, "pair_time", n);
      s.pair_partner = h5::read_uint32s(e, "pair_partner", n);
      s.pair_stamp = h5::read_uint32s(e, "pair_stamp", n);
    }
    const auto c = h5::read_uint64s(e, "counts", 8);
    s.counts = {c[0], c[1], c[2], c[3], c[4]};
    s.events_at_mark = c[7];
    s.stall_mark = h5::read_double_attribute(e, "stall_mark");
    if (format >= 2 || h5::has_attribute(e, "booked_body_force_work"))
      s.booked_body_force_work = read_finite_attribute(e, "booked_body_force_work");
    h5::Handle l = h5::open_group(e, "ledger");
    s.ledger = read_checked(l.get(), [&] { return read_ledger(l.get()); });
    return s;
  });
  if (const std::string problem = ed_state_problem(s); !problem.empty()) throw damaged_checkpoint(e, problem);
  return s;
}

EdState read_ed_state(hid_t e, const EdSettings& settings) {
  EdState s = read_ed_state(e);
  if (const std::string problem = ed_state_problem(s, settings); !problem.empty())
    throw damaged_checkpoint(e, problem);
  return s;
}

void write_checkpoint(const std::string& path, const std::string& config,
                      const std::map<std::string, std::size_t>& output_rows,
                      const std::function<void(hid_t)>& save_state) {
  const std::string tmp = path + ".tmp";
  std::filesystem::remove(tmp);
  h5::File f = h5::File::create(tmp, checkpoint_header_bytes);
  {
    h5::Handle root = h5::group(f.id(), "/");
    h5::set_attribute(root.get(), "config", config);
    h5::Handle rows = h5::group(f.id(), "/output_rows");
    for (const auto& [name, n] : output_rows) {
      std::string key = name;
      std::replace(key.begin(), key.end(), '/', '|');
      h5::set_attribute(rows.get(), key, static_cast<std::int64_t>(n));
    }
  }
  save_state(f.id());
  f.close();
  seal_checkpoint(tmp);
  std::filesystem::rename(tmp, path);
  sync_directory_of(path);
}

std::string read_checkpoint_config(const std::string& path) {
  const h5::File f = open_sealed(path);
  return read_checked(f.id(), [&] {
    h5::Handle root = h5::open_group(f.id(), "/");
    return h5::read_string_attribute(root.get(), "config");
  });
}

LoadedCheckpoint read_checkpoint(const std::string& path) {
  LoadedCheckpoint r{open_sealed(path), {}, {}};
  const hid_t f = r.file.id();
  h5::Handle rows = read_checked(f, [&] {
    h5::Handle root = h5::open_group(f, "/");
    r.config = h5::read_string_attribute(root.get(), "config");
    // What the scenario opens next: missing, it would be reported as an HDF5 error.
    for (const char* group : {"/engine", "/observers"}) h5::open_group(f, group);
    return h5::open_group(f, "/output_rows");
  });
  read_checked(rows.get(), [&] {
    for (std::string key : h5::attribute_names(rows.get())) {
      const std::uint64_t n = read_count_attribute(rows.get(), key);
      std::replace(key.begin(), key.end(), '|', '/');
      r.output_rows[key] = static_cast<std::size_t>(n);
    }
  });
  return r;
}

}  // namespace shaker
