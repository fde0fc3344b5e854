// The shared flags of the scenes (the run's, then the box's) and what they derive: the
// particle count, the contact spec, the bottom wall's parameters. Their checks are in
// scene_validation.cpp, the layering of presets, configs and stopped runs under them in
// scene_layering.cpp.
#include "scene_options.hpp"

#include <algorithm>
#include <cmath>
#include <string>
#include <tuple>
#include <vector>

#include "common/output_flags.hpp"
#include "shaker/init/state_file.hpp"

namespace shaker {

std::string format_number(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

void require(bool ok, const std::string& message) {
  if (!ok) throw std::invalid_argument(message);
}


std::size_t BoxOptions::particle_count() const {
  if (initial_state_count) return *initial_state_count;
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

double SceneOptions::fastest_expected_impact() const {
  return fastest_impact_speed * std::sqrt(std::max(driving_temperature(), initial_temperature));
}

Particles SceneOptions::initial_particles() const {
  if (initial_state_file.empty()) return initial_state(initial_state_spec(), box());
  Particles p = read_state_file(initial_state_file);
  // A box narrower than the state's would fold its disks onto each other.
  for (std::size_t i = 0; i < p.size(); ++i)
    if (std::isfinite(p.x[i]) && !(p.x[i] >= -1 && p.x[i] <= lx + 1))
      throw std::invalid_argument("--initial-state " + initial_state_file + ": disk " + std::to_string(i) + " at x = " +
                                  format_number(p.x[i]) + " is outside the box's [0, " + format_number(lx) +
                                  "): the state is of another box (--lx)");
  // A soft-disk state holds the overlaps of its contacts; deeper ones would start with
  // more energy stored than the fastest impact brings.
  const double max_overlap = engine == "dem" ? fastest_expected_impact() * tc / M_PI : 0;
  if (const std::string problem = starting_state_problem(p, box(), max_overlap); !problem.empty())
    throw std::invalid_argument("--initial-state " + initial_state_file + ": " + problem);
  return p;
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
  app.add_option("--initial-state", o.initial_state_file,
                 "start from the disks in this HDF5 file (x, y, vx, vy and id at its root, or a run's last "
                 "snapshot) instead of drawing them from --seed; N is theirs");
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

}  // namespace shaker
