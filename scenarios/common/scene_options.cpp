#include "scene_options.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstdint>
#include <limits>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <unistd.h>
#include <vector>
#include <cstdio>
#include <sstream>
#include <stdexcept>

#include "common/output_flags.hpp"
#include "shaker/ed/cell_grid.hpp"
#include "shaker/init/initial_state.hpp"
#include "shaker/io/checkpoint.hpp"
#include "shaker/io/h5_file.hpp"
#include "shaker/io/run_files.hpp"
#include "shaker/util/physical_memory.hpp"

namespace shaker {

std::string format_number(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

void require(bool ok, const std::string& message) {
  if (!ok) throw std::invalid_argument(message);
}

std::optional<UniformGravity> gravity_of(const std::vector<double>& flag) {
  if (flag.empty()) return std::nullopt;
  for (const double g : flag) require(std::isfinite(g), "--gravity " + format_number(g) + " is not a finite number");
  const double size = std::hypot(flag[0], flag[1]);
  require(size <= max_gravity, "--gravity " + format_number(flag[0]) + " " + format_number(flag[1]) +
                                   ": its size " + format_number(size) + " is beyond " + format_number(max_gravity) +
                                   " (m g sigma in T_wall: the gas would be a heap pressed into a layer of " +
                                   format_number(1 / size) + " diameters)");
  return UniformGravity{flag[0], flag[1]};
}

void check_snapshot_every(double snapshot_every, double rho_every) {
  require(std::isfinite(snapshot_every) && snapshot_every >= 0,
          "--snapshot-every " + format_number(snapshot_every) + " must be finite and not negative");
  if (snapshot_every == 0 || !(rho_every > 0)) return;
  const double intervals = snapshot_every / rho_every;
  require(std::round(intervals) >= 1 && std::abs(intervals - std::round(intervals)) <= 1e-9 * intervals,
          "--snapshot-every " + format_number(snapshot_every) + " is not a multiple of --rho-every " +
              format_number(rho_every) + ", the samples snapshots are taken at");
}

void require_whole_bins(double width, double length, const std::string& flag, const std::string& length_flag) {
  if (!(width > 0) || !(length >= width) || !std::isfinite(length / width)) return;
  const double bins = length / width, whole = std::round(bins);
  if (std::abs(bins - whole) <= 1e-9 * bins) return;
  const double fewer = std::floor(bins), more = std::ceil(bins);
  std::string nearest = format_number(length / more) + " (" + format_number(more) + " bins)";
  if (fewer >= 1) nearest = format_number(length / fewer) + " (" + format_number(fewer) + " bins) or " + nearest;
  require(false, flag + " " + format_number(width) + " does not divide " + length_flag + " " + format_number(length) +
                     " into whole bins (" + format_number(bins) + "); the nearest widths that do: " + nearest);
}

namespace {
std::string str(double v) { return format_number(v); }
void require_finite(double v, const char* flag) {
  require(std::isfinite(v), std::string(flag) + " " + str(v) + " is not a finite number");
}

// A rough upper estimate of what a run holds in memory, per disk and per unit of box
// area (the cell grids), from the engines' measured bytes per disk (bench/README.md).
constexpr double bytes_per_disk = 600;
constexpr double bytes_per_unit_area = 16;
}  // namespace

std::size_t BoxOptions::particle_count() const {
  if (n) return *n;
  // n0 is the density of the gas around a planted nucleus, which holds its share on top.
  const double planted = std::clamp(nucleus, 0.0, lx) * (1 - nucleus_density);
  const double count = std::round(n0.value_or(default_density) * (lx - planted) * ly);
  // Saturates rather than overflows; validate() refuses counts past the 32-bit ids.
  return count < 1e18 ? static_cast<std::size_t>(count) : std::size_t(1e18);
}

WallParameters SceneOptions::bottom_wall_parameters() const {
  return {.side = WallSide::bottom,
          .temperature = wall_temperature,
          .vibration_speed = vibration_speed,
          .vibration_frequency = vibration_frequency,
          .seed = seed};
}

ContactSpec SceneOptions::contact() const {
  const double speed_scale = std::sqrt(std::max(driving_temperature(), initial_temperature));
  return {.restitution = 1 - 2 * q,
          .contact_time = tc,
          .steps_per_contact = steps_per_contact,
          .matched_up_to_speed = fastest_impact_speed * speed_scale,
          .speed_scale = speed_scale};
}

// Thermal: its temperature. Vibrating: a disk leaves with up to its speed plus 2 A w, and
// a gas driven so has a temperature of order (A w)^2. Elastic: the wall adds nothing.
double BoxOptions::driving_temperature() const {
  if (bottom_wall == ThermalRule::name) return wall_temperature;
  if (bottom_wall == VibratingRule::name) return vibration_speed * vibration_speed;
  return 0;
}

NeighborMethod RunOptions::neighbor_method() const {
  return neighbor == "kdtree" ? NeighborMethod::kd_tree : NeighborMethod::cell_list;
}

namespace {

std::vector<std::string> wall_rule_list() {
  std::vector<std::string> names;
  std::apply([&](auto... rule) { (names.emplace_back(rule.name), ...); }, RegisteredWallRules{});
  return names;
}

}  // namespace

namespace {

// A stopped run's flags as this build names them. The older builds' flags differ in two
// ways: a flag whose default changed after it was introduced is absent where the run used
// its first default (--adapt-skin, first false), and --contact-model (plain or matched) is
// now --contact-law (linear or matched).
std::string flags_of_this_build(const std::string& stored, const CLI::App& app) {
  std::string out;
  std::istringstream in(stored);
  for (std::string line; std::getline(in, line);) {
    if (line.starts_with("contact-model=")) {
      std::string value = line.substr(line.find('=') + 1);
      if (value == "plain") value = std::string(LinearSpringDashpot::name);
      if (value == "\"plain\"") value = "\"" + std::string(LinearSpringDashpot::name) + "\"";
      line = "contact-law=" + value;
    }
    out += line + "\n";
  }
  for (const auto& [key, first_default] : {std::pair<std::string, std::string>{"adapt-skin", "false"}})
    if (app.get_option_no_throw("--" + key) != nullptr && out.find("\n" + key + "=") == std::string::npos &&
        !out.starts_with(key + "="))
      out += key + "=" + first_default + "\n";
  return out;
}

}  // namespace

void add_contact_law_option(CLI::App& app, std::string& law) {
  std::string help = "dem: the contact law:";
  std::vector<std::string> names;
  std::apply(
      [&](auto... l) { ((help += " " + std::string(l.name) + " (" + std::string(l.summary) + ");", names.emplace_back(l.name)), ...); },
      RegisteredContactLaws{});
  help.back() = '.';
  help += " --contact-model and plain are the older spellings of --contact-law and linear";
  app.add_option("--contact-law,--contact-model", law, help)
      ->transform([](std::string name) { return name == "plain" ? std::string(LinearSpringDashpot::name) : name; })
      ->check(CLI::IsMember(names))
      ->capture_default_str();
}

void add_engine_options(CLI::App& app, RunOptions& o) {
  app.add_option("--engine", o.engine, "dem: soft disks (time-stepped, parallel); ed: hard disks (event-driven, serial)")
      ->check(CLI::IsMember({"dem", "ed"}))
      ->capture_default_str();
  app.add_option("--tc-model-time", o.tc_model_time,
                 "ed: a collision within this time of a disk's previous one is elastic (TC model, Luding & McNamara 1998)")
      ->capture_default_str();
  app.add_option("--tc", o.tc, "dem: contact time t_c [sigma sqrt(m / T_wall)]")->capture_default_str();
  app.add_option("--steps-per-contact", o.steps_per_contact, "dem: time steps per contact time: dt = t_c / this")
      ->capture_default_str();
  add_contact_law_option(app, o.contact_law);
}

void add_run_options(CLI::App& app, RunOptions& o) {
  add_engine_options(app, o);
  app.add_option("--q", o.q, "dissipation: restitution alpha = 1 - 2 q, q in [0, 0.5)")->capture_default_str();
  app.add_option("--t-end", o.t_end, "simulated time to reach")->capture_default_str();
  app.add_option("--t-equil", o.t_equil, "time averages start after this time")->capture_default_str();
  app.add_option("--sample-every", o.sample_every, "interval of time series and profile samples")
      ->capture_default_str();
  app.add_option("--skin", o.skin,
                 "Verlet skin of the first list (of every list with --no-adapt-skin); a list is rebuilt when a disk "
                 "has moved skin / 2 [sigma]")
      ->capture_default_str();
  app.add_flag("--adapt-skin,!--no-adapt-skin", o.adapt_skin,
               "dem: each list build chooses the next skin from how soon the fastest disks forced it, balancing "
               "builds against the list's length (the default); --no-adapt-skin holds --skin fixed")
      ->default_str(o.adapt_skin ? "true" : "false");  // a flag captures none: the config would read "false"
  app.add_option("--neighbor", o.neighbor, "neighbor list builder")
      ->check(CLI::IsMember({"cells", "kdtree"}))
      ->capture_default_str();
  app.add_option("--reorder-every", o.reorder_every, "neighbor builds between reorderings by cell (0: never)")
      ->capture_default_str();
  app.add_option("--seed", o.seed, "random seed (initial state and thermal wall), 0 to 2^64 - 1")
      ->check(uint64_validator())
      ->capture_default_str();
  app.add_option("--threads", o.threads, "worker threads (0: all cores)")->capture_default_str();
  add_output_flags(app, o.out, o.overwrite, o.resume, o.quiet, "run");
  add_check_flag(app, o.check);
  app.add_option("--checkpoint-every", o.checkpoint_every, "wall seconds between checkpoints (0: only when stopped)")
      ->capture_default_str();
  app.add_option("--stop-at", o.stop_at,
                 "stop at this simulated time as SIGINT would (checkpoint, exit status 130), to continue with --resume");
}

void add_box_options(CLI::App& app, BoxOptions& o) {
  auto* n = app.add_option("--n", o.n, "number of disks")->check(uint64_validator());
  auto* n0 = app.add_option("--n0", o.n0, "global number density N / (Lx Ly) [1/sigma^2] (default 0.15)");
  n->excludes(n0);
  app.add_option("--lx", o.lx, "box width, periodic [sigma]")->capture_default_str();
  app.add_option("--ly", o.ly, "box height, between the walls [sigma]")->capture_default_str();
  app.add_option("--bottom-wall", o.bottom_wall, "bottom wall rule: " + wall_rule_names())
      ->check(CLI::IsMember(wall_rule_list()))
      ->capture_default_str();
  app.add_option("--wall-temperature", o.wall_temperature, "thermal bottom wall: its temperature [T_wall]")
      ->capture_default_str();
  app.add_option("--vibration-speed", o.vibration_speed,
                 "vibrating bottom wall: amplitude A w of its velocity A w cos(w t) (small-amplitude limit)")
      ->capture_default_str();
  app.add_option("--vibration-frequency", o.vibration_frequency, "vibrating bottom wall: angular frequency w")
      ->capture_default_str();
  app.add_option("--initial-temperature", o.initial_temperature, "temperature of the initial Maxwellian")
      ->capture_default_str();
  app.add_option("--nucleus", o.nucleus,
                 "plant a bubble: a band this wide at x = lx / 2 where the gas starts thinner, n0 staying the "
                 "density around it (0: none) [sigma]")
      ->capture_default_str();
  app.add_option("--nucleus-density", o.nucleus_density,
                 "the planted band's density, as a share of the rest's, in [0, 1)")
      ->capture_default_str();
  app.add_option("--rho-every", o.rho_every, "interval of rho(x, t) rows")->capture_default_str();
  app.add_option("--rho-bin", o.rho_bin, "bin width of rho(x, t) [sigma]")->capture_default_str();
  app.add_option("--profile-bin", o.profile_bin, "bin height of the y profiles [sigma]")->capture_default_str();
}

void add_scene_options(CLI::App& app, SceneOptions& o) {
  app.set_config("--config", "", "read flags from a TOML/INI file (key = value, keys as the long flags)")
      ->check(config_file_validator());
  app.allow_config_extras(CLI::config_extras_mode::error);
  add_box_options(app, o);
  add_run_options(app, o);
}

void validate(const SceneOptions& o) {
  for (const auto& [v, flag] : {std::pair{o.lx, "--lx"}, {o.ly, "--ly"}, {o.q, "--q"}, {o.tc, "--tc"},
                                {o.steps_per_contact, "--steps-per-contact"}, {o.wall_temperature, "--wall-temperature"},
                                {o.vibration_speed, "--vibration-speed"}, {o.vibration_frequency, "--vibration-frequency"},
                                {o.initial_temperature, "--initial-temperature"}, {o.t_end, "--t-end"},
                                {o.t_equil, "--t-equil"}, {o.sample_every, "--sample-every"},
                                {o.rho_every, "--rho-every"}, {o.rho_bin, "--rho-bin"}, {o.profile_bin, "--profile-bin"},
                                {o.skin, "--skin"}, {o.checkpoint_every, "--checkpoint-every"},
                                {o.tc_model_time, "--tc-model-time"}, {o.nucleus, "--nucleus"},
                                {o.nucleus_density, "--nucleus-density"}})
    require_finite(v, flag);
  if (o.n0) require_finite(*o.n0, "--n0");
  if (o.stop_at) require_finite(*o.stop_at, "--stop-at");

  require(o.lx >= 1, "--lx " + str(o.lx) + " is below one diameter");
  require(o.ly > 1, "--ly " + str(o.ly) + " leaves the disks no room to move between the walls (needs > 1)");
  if (o.engine == "dem")
    require(o.lx >= 3 * (1 + o.skin), "--lx " + str(o.lx) + " is below 3 (1 + skin) = " + str(3 * (1 + o.skin)) +
                                          ", the narrowest periodic box the neighbor list supports");
  else
    require(o.lx >= ed::CellGrid::periodic_cells_at_least * ed::CellGrid::margin,
            "--lx " + str(o.lx) + " is below " + std::to_string(ed::CellGrid::periodic_cells_at_least) +
                " cells of 1 + " + str(ed::CellGrid::margin - 1) +
                " diameters, the narrowest periodic box the event-driven engine supports");
  if (o.n0) require(*o.n0 > 0, "--n0 " + str(*o.n0) + " must be positive");
  // The flag that sets the number of disks, as the user gave it.
  std::string count_flag = o.n ? "--n " + std::to_string(*o.n) : "--n0 " + str(o.n0.value_or(o.default_density));
  if (!o.n && o.nucleus > 0)
    count_flag += " around --nucleus " + str(o.nucleus) + " of --nucleus-density " + str(o.nucleus_density);
  require(o.particle_count() > 0, count_flag + " puts no disk in the box");
  require(o.particle_count() < std::numeric_limits<std::uint32_t>::max(),
          count_flag + " gives " + std::to_string(o.particle_count()) + " disks, more than the 32-bit disk ids hold");
  const double phi = M_PI / 4 * o.density();
  require(phi <= max_area_fraction, count_flag + " gives area fraction " + str(phi) + " (n0 = " + str(o.density()) +
                                        "), above " + str(max_area_fraction) + ": it cannot be packed");
  const double memory = physical_memory_bytes();
  const double disks_bytes = bytes_per_disk * o.particle_count(), box_bytes = bytes_per_unit_area * o.lx * o.ly;
  require(memory == 0 || disks_bytes + box_bytes < 0.8 * memory,
          (disks_bytes > box_bytes ? count_flag : "--lx " + str(o.lx) + " --ly " + str(o.ly)) +
              " needs about " + str((disks_bytes + box_bytes) / 1e9) + " GB, more than this machine's " +
              str(memory / 1e9) + " GB can hold");

  require(o.q >= 0 && o.q < 0.5, "--q " + str(o.q) + " is outside [0, 0.5)");
  require(o.tc > 0, "--tc " + str(o.tc) + " must be positive");
  require(o.steps_per_contact > 0, "--steps-per-contact " + str(o.steps_per_contact) + " must be positive");
  require(o.wall_temperature > 0, "--wall-temperature " + str(o.wall_temperature) + " must be positive");
  require(o.vibration_speed >= 0, "--vibration-speed " + str(o.vibration_speed) + " must not be negative");
  require(o.vibration_frequency >= 0,
          "--vibration-frequency " + str(o.vibration_frequency) + " must not be negative");
  require(o.initial_temperature >= 0, "--initial-temperature " + str(o.initial_temperature) + " is negative");
  require(o.nucleus >= 0 && o.nucleus < o.lx,
          "--nucleus " + str(o.nucleus) + " must be in [0, lx = " + str(o.lx) + ")");
  require(o.nucleus_density >= 0 && o.nucleus_density < 1,
          "--nucleus-density " + str(o.nucleus_density) + " must be in [0, 1): a share of the rest's density");
  require(o.t_end > 0, "--t-end " + str(o.t_end) + " must be positive");
  require(o.t_equil >= 0 && o.t_equil < o.t_end,
          "--t-equil " + str(o.t_equil) + " must be in [0, t_end = " + str(o.t_end) + ")");
  require(o.sample_every > 0, "--sample-every " + str(o.sample_every) + " must be positive");
  require(o.rho_every > 0, "--rho-every " + str(o.rho_every) + " must be positive");
  require(o.rho_bin > 0 && o.rho_bin <= o.lx, "--rho-bin " + str(o.rho_bin) + " must be in (0, lx]");
  require(o.lx / o.rho_bin < 1e8, "--rho-bin " + str(o.rho_bin) + " gives more than 1e8 bins across --lx " + str(o.lx));
  require_whole_bins(o.rho_bin, o.lx, "--rho-bin", "--lx");
  require(o.profile_bin > 0 && o.profile_bin <= o.ly, "--profile-bin " + str(o.profile_bin) + " must be in (0, ly]");
  require(o.ly / o.profile_bin < 1e8,
          "--profile-bin " + str(o.profile_bin) + " gives more than 1e8 bins across --ly " + str(o.ly));
  require(o.skin > 0, "--skin " + str(o.skin) + " must be positive");
  require(o.reorder_every >= 0, "--reorder-every " + std::to_string(o.reorder_every) + " is negative");
  require(o.threads >= 0, "--threads " + std::to_string(o.threads) + " is negative");
  require(o.checkpoint_every >= 0, "--checkpoint-every " + str(o.checkpoint_every) + " is negative");
  require(o.tc_model_time >= 0, "--tc-model-time " + str(o.tc_model_time) + " is negative");
  if (o.stop_at) require(*o.stop_at > 0, "--stop-at " + str(*o.stop_at) + " must be positive");

  // The window [t_equil, t_end] must hold a sample before the one at t_end, else the
  // powers, rates and p_xx it averages have no time to average over.
  const double first_in_window = std::ceil(o.t_equil / o.sample_every - 1e-9) * o.sample_every;
  require(first_in_window < o.t_end * (1 - 1e-9),
          "--t-equil " + str(o.t_equil) + " leaves no sample (every " + str(o.sample_every) +
              ") before --t-end " + str(o.t_end) + ": lower --t-equil or --sample-every");

  if (o.engine != "dem") return;
  const double dt = o.tc / o.steps_per_contact;
  require(o.t_end / dt < 9e15, "--t-end " + str(o.t_end) + " needs more than 9e15 steps of " + str(dt));
  require(o.sample_every >= dt, "--sample-every " + str(o.sample_every) + " is shorter than the time step " + str(dt));
  require(o.rho_every >= dt, "--rho-every " + str(o.rho_every) + " is shorter than the time step " + str(dt));
  const double fastest = fastest_impact_speed * std::sqrt(std::max(o.driving_temperature(), o.initial_temperature));
  // A wall reflects a disk where a hard disk would be; if the gap between a disk and the
  // two walls is shorter than a step of a fast disk, the reflection lands past the other
  // wall.
  require(o.ly - 1 >= fastest * dt, "--ly " + str(o.ly) + " leaves a gap of " + str(o.ly - 1) +
                                        " between a disk and the walls, less than one step of a fast disk (" +
                                        str(fastest * dt) + "): raise --ly, or shorten the step");
  const double overlap = fastest * o.tc / M_PI;
  require(overlap <= max_expected_overlap,
          "--tc " + str(o.tc) + " lets the fastest expected impacts (relative speed " + str(fastest) +
              ") overlap by " + str(overlap) + " diameters, more than " + str(max_expected_overlap) +
              ": lower --tc to at most " + str(max_expected_overlap * M_PI / fastest));
  // Refuses a time step the law cannot be calibrated at.
  with_contact_law(o.contact_law, [&](auto law) { return (decltype(law)::type::calibrate(o.contact()), 0); });
}

namespace {

std::optional<int> parse_into(CLI::App& app, int argc, const char* const* argv) {
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::ConfigError& e) {
    // CLI11 words an unknown key (or section.key) as "INI was not able to parse <key>".
    const std::string what = e.what(), prefix = "INI was not able to parse ";
    std::string key = what.starts_with(prefix) ? what.substr(prefix.size()) : std::string();
    if (key.ends_with(".++") || key.ends_with(".--"))  // CLI11's marks of a section's start and end
      std::fprintf(stderr, "%s: error: --config: unknown section [%s] (the flags take no sections)\n",
                   app.get_name().c_str(), key.substr(0, key.size() - 3).c_str());
    else if (!key.empty())
      std::fprintf(stderr, "%s: error: --config: unknown key %s (keys are the long flags, without --)\n",
                   app.get_name().c_str(), key.c_str());
    else
      std::fprintf(stderr, "%s: error: --config: %s\n", app.get_name().c_str(), what.c_str());
    return 2;
  } catch (const CLI::ParseError& e) {
    std::fprintf(stderr, "%s: error: %s\n", app.get_name().c_str(), e.what());
    return 2;
  }
  // CLI11 reads an empty value as 0 (`--q ''` would run an elastic gas).
  for (const CLI::Option* option : app.get_options()) {
    for (const std::string& value : option->results())
      if (value.find_first_not_of(" \t") == std::string::npos && option->get_type_size() != 0) {
        std::fprintf(stderr, "%s: error: %s has an empty value\n", app.get_name().c_str(),
                     option->get_name().c_str());
        return 2;
      }
  }
  return std::nullopt;
}

}  // namespace

// A value as the comparison of a resumed run's flags sees it: numbers (and lists of
// them) by value, so that 200.0 is 200; anything else as written.
std::string canonical_value(const std::string& text) {
  std::string out, token;
  auto flush = [&]() -> bool {
    if (token.empty()) return true;
    char* end = nullptr;
    const double v = std::strtod(token.c_str(), &end);
    if (end != token.c_str() + token.size()) return false;
    char buffer[32];
    std::snprintf(buffer, sizeof buffer, "%.17g", v);
    out += buffer;
    out += ' ';
    token.clear();
    return true;
  };
  for (const char c : text) {
    if (c == '[' || c == ']' || c == ',' || c == ' ' || c == '"') {
      if (!flush()) return text;
    } else {
      token += c;
    }
  }
  return flush() ? out : text;
}

// key=value lines of a CLI11 config text, without the keys a resumed run may change:
// key -> (value as written, value as compared).
std::map<std::string, std::pair<std::string, std::string>> trajectory_keys(const std::string& config) {
  // --out too: the checkpoint was found through it, whatever its spelling (rel.h5,
  // ./rel.h5, its absolute path, a link to it).
  static const std::set<std::string> free = {"t-end", "threads", "quiet", "resume", "checkpoint-every",
                                             "overwrite", "config", "stop-at", "out", "check"};
  std::map<std::string, std::pair<std::string, std::string>> keys;
  std::istringstream in(config);
  for (std::string line; std::getline(in, line);) {
    const auto eq = line.find('=');
    if (eq == std::string::npos) continue;
    const std::string key = line.substr(0, eq);
    const std::string value = line.substr(eq + 1);
    if (!free.count(key)) keys[key] = {value, canonical_value(value)};
  }
  return keys;
}

namespace {


// Every flag in effect as a config file. Unset optional flags (written as an empty
// string) are left out so that the text parses back to the same options.
std::string config_text_of(const CLI::App& app) {
  std::istringstream in(app.config_to_str(true, false));
  std::string text;
  for (std::string line; std::getline(in, line);)
    if ((line.size() < 3 || line.compare(line.size() - 3, 3, "=\"\"") != 0) && !line.starts_with("check="))
      text += line + "\n";
  return text;
}

// The value of `key` in effect before the command line: its last line in `defaults`
// ("key=value", the value perhaps quoted as a --config file's), or nan.
double default_value(const std::vector<std::pair<std::string, std::string>>& defaults, const std::string& key) {
  for (auto it = defaults.rbegin(); it != defaults.rend(); ++it)
    if (it->first == key) {
      std::string value = it->second.substr(it->second.find('=') + 1);
      std::erase(value, '"');
      char* end = nullptr;
      const double v = std::strtod(value.c_str(), &end);
      return end != value.c_str() && *end == '\0' ? v : std::nan("");
    }
  return std::nan("");
}

// A value in effect: the user's (command line or --config), else the defaults', else the
// flag's own default. NaN where it is not a number.
double value_in_effect(const CLI::App& first, const std::vector<std::pair<std::string, std::string>>& defaults,
                       const std::string& key) {
  const CLI::Option* flag = first.get_option_no_throw("--" + key);
  if (flag == nullptr) return std::nan("");
  if (flag->count() > 0) {
    try {
      return flag->as<double>();
    } catch (const CLI::Error&) {
      return std::nan("");
    }
  }
  const double value = default_value(defaults, key);
  if (!std::isnan(value)) return value;
  char* end = nullptr;
  const std::string text = flag->get_default_str();
  const double v = std::strtod(text.c_str(), &end);
  return end != text.c_str() && *end == '\0' ? v : std::nan("");
}

// A preset that keeps N (ScenePreset::held_count): the box's width from the density and
// height in effect, unless --lx is set. A --n given is the count held, at the preset's
// density (which --n otherwise replaces).
void hold_count(const CLI::App& first, const ScenePreset& preset,
                std::vector<std::pair<std::string, std::string>>& defaults) {
  if (first.get_option("--lx")->count() > 0 ||
      std::any_of(defaults.begin(), defaults.end(), [](const auto& d) { return d.first == "lx"; }))
    return;
  // The preset's own lines under the defaults: those a flag of the user's excluded (its
  // --n0 under a --n) still say the density the count is held at.
  std::vector<std::pair<std::string, std::string>> layered;
  for (const std::string& line : preset.flags) layered.emplace_back(line.substr(0, line.find('=')), line);
  layered.insert(layered.end(), defaults.begin(), defaults.end());
  auto in_effect = [&](const std::string& key) { return value_in_effect(first, layered, key); };
  const CLI::Option* n = first.get_option("--n");
  const double configured = default_value(defaults, "n");
  const double count = n->count() > 0 ? n->as<double>() : std::isnan(configured) ? double(preset.held_count) : configured;
  const double n0 = in_effect("n0"), ly = in_effect("ly");
  // Left to validation when the density or height is not a positive number.
  if (!(n0 > 0) || !(ly > 0) || !std::isfinite(count / (n0 * ly))) return;
  char lx[40];
  std::snprintf(lx, sizeof lx, "lx=%.12g", count / (n0 * ly));
  defaults.emplace_back("lx", lx);
}

// Bins along the periodic x that the user did not set (a flag's default, a preset's) and
// that do not tile the box in effect become the nearest width that does, so that the
// recorded flags say what the run does. A width the user set is checked as given
// (require_whole_bins).
void fit_bins_along_x(const CLI::App& first, std::vector<std::pair<std::string, std::string>>& defaults) {
  const double lx = value_in_effect(first, defaults, "lx");
  if (!(lx > 0) || !std::isfinite(lx)) return;
  for (const char* key : {"rho-bin", "phase-bin"}) {
    const CLI::Option* flag = first.get_option_no_throw(std::string("--") + key);
    if (flag == nullptr || flag->count() > 0) continue;
    const double width = value_in_effect(first, defaults, key);
    if (!(width > 0) || !(width <= lx)) continue;  // left to validation
    const double bins = std::round(lx / width);
    if (std::abs(lx / width - bins) <= 1e-9 * bins) continue;
    char line[64];
    std::snprintf(line, sizeof line, "%s=%.12g", key, lx / bins);
    std::erase_if(defaults, [&](const auto& d) { return d.first == key; });
    defaults.emplace_back(key, line);
  }
}

// The program attribute of a run's file ("" if the file or the attribute is not there, or
// it cannot be read).
std::string program_of(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) return "";
  try {
    const h5::File f = h5::File::open_read(path);
    const h5::Handle root = h5::open_group(f.id(), "/");
    return h5::has_attribute(root.get(), "program") ? h5::read_string_attribute(root.get(), "program") : "";
  } catch (const std::exception&) {
    return "";
  }
}

// Parses argv again over `defaults` (key, config line; in order): a --config of the
// user's is folded in over them (CLI11 reads one config file) and the command line goes
// over both. `config_text` receives the flags in effect.
std::optional<int> parse_over(const std::function<void(CLI::App&)>& declare, int argc, char** argv,
                              const CLI::App& first, std::vector<std::pair<std::string, std::string>> defaults,
                              std::string& config_text, const ScenePreset* held = nullptr) {
  auto set_default = [&](const std::string& key, const std::string& line) {
    for (auto& d : defaults)
      if (d.first == key) return void(d.second = line);
    defaults.emplace_back(key, line);
  };
  std::vector<std::string> args;
  std::string user_config;
  for (int k = 0; k < argc; ++k) {
    const std::string a = argv[k];
    if (a == "--config" && k + 1 < argc) {
      user_config = argv[++k];
    } else if (a.starts_with("--config=")) {
      user_config = a.substr(std::string("--config=").size());
    } else {
      args.push_back(a);
    }
  }
  if (!user_config.empty()) {
    for (const CLI::ConfigItem& item : first.get_config_formatter_base()->from_file(user_config)) {
      std::string value;
      for (const std::string& v : item.inputs) value += (value.empty() ? "" : ",") + ("\"" + v + "\"");
      set_default(item.name, item.name + "=" + (item.inputs.size() == 1 ? value : "[" + value + "]"));
    }
  }
  if (held != nullptr && held->held_count > 0) hold_count(first, *held, defaults);
  fit_bins_along_x(first, defaults);
  const auto file = std::filesystem::temp_directory_path() / ("shaker-defaults-" + std::to_string(::getpid()) + ".ini");
  {
    std::ofstream f(file);
    for (const auto& d : defaults) f << d.second << "\n";
  }
  args.insert(args.end(), {"--config", file.string()});
  std::vector<const char*> cargs;
  for (const auto& a : args) cargs.push_back(a.c_str());
  CLI::App second;
  declare(second);
  auto code = parse_into(second, static_cast<int>(cargs.size()), cargs.data());
  std::filesystem::remove(file);
  if (code) return code;
  config_text = config_text_of(second);
  return std::nullopt;
}

// The preset's flags as defaults, less those that a flag the user gave excludes (a
// preset's --n0 under the user's --n).
std::vector<std::pair<std::string, std::string>> preset_defaults(const CLI::App& first, const ScenePreset& preset) {
  std::set<std::string> excluded;
  for (const CLI::Option* option : first.get_options())
    if (option->count() > 0)
      for (const CLI::Option* other : option->get_excludes()) excluded.insert(other->get_single_name());
  std::vector<std::pair<std::string, std::string>> defaults;
  for (const std::string& line : preset.flags) {
    const std::string key = line.substr(0, line.find('='));
    if (!excluded.count(key)) defaults.emplace_back(key, line);
  }
  return defaults;
}

}  // namespace

std::optional<int> parse_scene_options(const std::function<void(CLI::App&)>& declare, int argc, char** argv,
                                       const SceneOptions& o, std::string& config_text,
                                       const std::vector<ScenePreset>& presets) {
  CLI::App first;
  declare(first);
  if (auto code = parse_into(first, argc, argv)) return code;
  config_text = config_text_of(first);
  if (!o.resume) {
    if (presets.empty()) {
      // Parsed again only where a bin's default must be fitted to the box.
      std::vector<std::pair<std::string, std::string>> fitted;
      fit_bins_along_x(first, fitted);
      return fitted.empty() ? std::nullopt : parse_over(declare, argc, argv, first, fitted, config_text);
    }
    const ScenePreset& preset = find_preset(presets, o.preset);
    return parse_over(declare, argc, argv, first, preset_defaults(first, preset), config_text, &preset);
  }

  // Parse again on top of the checkpointed run's flags (its preset's among them).
  const std::string name = first.get_name();
  const std::string checkpoint = checkpoint_path_for(RunFiles::resolve(o.out));
  // Another program's stopped run: its flags would read as unknown keys of this one's.
  if (const std::string writer = program_of(RunFiles::resolve(o.out) + ".partial");
      !writer.empty() && writer != "shaker" && writer != name) {
    std::fprintf(stderr, "%s: error: --resume: %s is a stopped %s run, not a %s one: continue it with %s\n",
                 name.c_str(), o.out.c_str(), writer.c_str(), name.c_str(), writer.c_str());
    return 1;
  }
  std::string stored;
  try {
    stored = read_checkpoint_config(checkpoint);
  } catch (const std::exception& e) {
    if (!std::filesystem::exists(checkpoint))
      std::fprintf(stderr, "%s: error: --resume: no checkpoint %s\n", name.c_str(), checkpoint.c_str());
    else
      std::fprintf(stderr, "%s: error: --resume: %s\n", name.c_str(), e.what());
    return 1;
  }
  stored = flags_of_this_build(stored, first);
  // The stopped run's flags become the defaults, less its own --stop-at, which is spent
  // (a new one may be given).
  std::vector<std::pair<std::string, std::string>> defaults;
  {
    std::istringstream in(stored);
    for (std::string line; std::getline(in, line);)
      if (const auto eq = line.find('='); eq != std::string::npos && !line.starts_with("stop-at="))
        defaults.emplace_back(line.substr(0, eq), line);
  }
  if (auto code = parse_over(declare, argc, argv, first, defaults, config_text)) return code;
  const auto was = trajectory_keys(stored), now = trajectory_keys(config_text);
  for (const auto& [key, value] : now) {
    const auto it = was.find(key);
    // A flag newer than the stopped run left it at the flag's default.
    if (it == was.end())
      if (const CLI::Option* flag = first.get_option_no_throw("--" + key);
          flag != nullptr && canonical_value(flag->get_default_str()) == value.second)
        continue;
    if (it == was.end() || it->second.second != value.second) {
      std::fprintf(stderr, "%s: error: --resume: --%s %s differs from the checkpointed run's %s\n", name.c_str(),
                   key.c_str(), value.first.c_str(), it == was.end() ? "(unset)" : it->second.first.c_str());
      return 1;
    }
  }
  return std::nullopt;
}

}  // namespace shaker
