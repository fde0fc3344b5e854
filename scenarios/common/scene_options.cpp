#include "scene_options.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <unistd.h>
#include <vector>
#include <cstdio>
#include <sstream>
#include <stdexcept>

#include "shaker/init/initial_state.hpp"
#include "shaker/io/checkpoint.hpp"

namespace shaker {

namespace {
std::string str(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}
void require(bool ok, const std::string& message) {
  if (!ok) throw std::invalid_argument(message);
}
}  // namespace

std::size_t SceneOptions::particle_count() const {
  if (n) return *n;
  return static_cast<std::size_t>(std::llround(n0.value_or(default_density) * lx * ly));
}

NeighborMethod SceneOptions::neighbor_method() const {
  return neighbor == "kdtree" ? NeighborMethod::kd_tree : NeighborMethod::cell_list;
}

void add_scene_options(CLI::App& app, SceneOptions& o) {
  app.set_config("--config", "", "read flags from a TOML/INI file (key = value, keys as the long flags)");
  auto* n = app.add_option("--n", o.n, "number of disks");
  auto* n0 = app.add_option("--n0", o.n0, "global number density N / (Lx Ly) [1/sigma^2] (default 0.15)");
  n->excludes(n0);
  app.add_option("--lx", o.lx, "box width, periodic [sigma]")->capture_default_str();
  app.add_option("--ly", o.ly, "box height, between the walls [sigma]")->capture_default_str();
  app.add_option("--engine", o.engine, "dem: soft disks (time-stepped, parallel); ed: hard disks (event-driven, serial)")
      ->check(CLI::IsMember({"dem", "ed"}))
      ->capture_default_str();
  app.add_option("--tc-model-time", o.tc_model_time,
                 "ed: a collision within this time of a disk's previous one is elastic (TC model, Luding & McNamara 1998)")
      ->capture_default_str();
  app.add_option("--q", o.q, "dissipation: restitution alpha = 1 - 2 q, q in [0, 0.5)")->capture_default_str();
  app.add_option("--tc", o.tc, "contact time t_c [sigma sqrt(m / T_wall)]")->capture_default_str();
  app.add_option("--steps-per-contact", o.steps_per_contact, "time steps per contact time: dt = t_c / this")
      ->capture_default_str();
  app.add_option("--wall-temperature", o.wall_temperature, "temperature of the thermal bottom wall [T_wall]")
      ->capture_default_str();
  app.add_option("--bottom-wall", o.bottom_wall, "bottom wall rule")
      ->check(CLI::IsMember({"thermal", "elastic"}))
      ->capture_default_str();
  app.add_option("--initial-temperature", o.initial_temperature, "temperature of the initial Maxwellian")
      ->capture_default_str();
  app.add_option("--t-end", o.t_end, "simulated time to reach")->capture_default_str();
  app.add_option("--t-equil", o.t_equil, "time averages start after this time")->capture_default_str();
  app.add_option("--sample-every", o.sample_every, "interval of time series and profile samples")
      ->capture_default_str();
  app.add_option("--rho-every", o.rho_every, "interval of rho(x, t) rows")->capture_default_str();
  app.add_option("--rho-bin", o.rho_bin, "bin width of rho(x, t) [sigma]")->capture_default_str();
  app.add_option("--profile-bin", o.profile_bin, "bin height of the y profiles [sigma]")->capture_default_str();
  app.add_option("--skin", o.skin, "Verlet skin; the list is rebuilt when a disk has moved skin / 2 [sigma]")
      ->capture_default_str();
  app.add_option("--neighbor", o.neighbor, "neighbor list builder")
      ->check(CLI::IsMember({"cells", "kdtree"}))
      ->capture_default_str();
  app.add_option("--reorder-every", o.reorder_every, "neighbor builds between reorderings by cell (0: never)")
      ->capture_default_str();
  app.add_option("--seed", o.seed, "random seed (initial state and thermal wall)")->capture_default_str();
  app.add_option("--threads", o.threads, "worker threads (0: all cores)")->capture_default_str();
  app.add_option("--out", o.out, "output HDF5 file")->required();
  app.add_flag("--overwrite", o.overwrite, "replace an existing output file once the run completes");
  app.add_flag("--quiet", o.quiet, "no progress on stderr");
  app.add_flag("--resume", o.resume, "continue the stopped run whose output is --out, from its checkpoint");
  app.add_option("--checkpoint-every", o.checkpoint_every, "wall seconds between checkpoints (0: only when stopped)")
      ->capture_default_str();
}

void validate(const SceneOptions& o) {
  require(o.lx >= 1, "--lx " + str(o.lx) + " is below one diameter");
  require(o.ly >= 1, "--ly " + str(o.ly) + " is below one diameter");
  require(o.lx >= 3 * (1 + o.skin), "--lx " + str(o.lx) + " is below 3 (1 + skin) = " + str(3 * (1 + o.skin)) +
                                        ", the narrowest periodic box the neighbor list supports");
  if (o.n0) require(*o.n0 > 0, "--n0 " + str(*o.n0) + " must be positive");
  require(o.particle_count() > 0, "the box holds no disk (--n " + std::to_string(o.particle_count()) + ")");
  const double phi = M_PI / 4 * o.density();
  require(phi <= max_area_fraction, "area fraction " + str(phi) + " (n0 = " + str(o.density()) +
                                        ") is above " + str(max_area_fraction) + " and cannot be packed");
  require(o.q >= 0 && o.q < 0.5, "--q " + str(o.q) + " is outside [0, 0.5)");
  require(o.tc > 0, "--tc " + str(o.tc) + " must be positive");
  require(o.steps_per_contact > 0, "--steps-per-contact " + str(o.steps_per_contact) + " must be positive");
  require(o.wall_temperature > 0, "--wall-temperature " + str(o.wall_temperature) + " must be positive");
  require(o.initial_temperature >= 0, "--initial-temperature " + str(o.initial_temperature) + " is negative");
  require(o.t_end > 0, "--t-end " + str(o.t_end) + " must be positive");
  require(o.t_equil >= 0 && o.t_equil < o.t_end,
          "--t-equil " + str(o.t_equil) + " must be in [0, t_end = " + str(o.t_end) + ")");
  require(o.sample_every > 0, "--sample-every " + str(o.sample_every) + " must be positive");
  require(o.rho_every > 0, "--rho-every " + str(o.rho_every) + " must be positive");
  require(o.rho_bin > 0 && o.rho_bin <= o.lx, "--rho-bin " + str(o.rho_bin) + " must be in (0, lx]");
  require(o.profile_bin > 0 && o.profile_bin <= o.ly, "--profile-bin " + str(o.profile_bin) + " must be in (0, ly]");
  require(o.skin > 0, "--skin " + str(o.skin) + " must be positive");
  require(o.reorder_every >= 0, "--reorder-every " + std::to_string(o.reorder_every) + " is negative");
  require(o.threads >= 0, "--threads " + std::to_string(o.threads) + " is negative");
  require(o.checkpoint_every >= 0, "--checkpoint-every " + str(o.checkpoint_every) + " is negative");
  require(o.sample_every >= o.tc / o.steps_per_contact,
          "--sample-every " + str(o.sample_every) + " is shorter than the time step");
  require(o.tc_model_time >= 0, "--tc-model-time " + str(o.tc_model_time) + " is negative");
  if (o.engine == "dem") calibrated_law(o.contact());  // refuses an unstable time step
}

namespace {

std::optional<int> parse_into(CLI::App& app, int argc, const char* const* argv) {
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::fprintf(stderr, "%s: error: %s\n", app.get_name().c_str(), e.what());
    return 2;
  }
  return std::nullopt;
}

// key=value lines of a CLI11 config text, without the keys a resumed run may change.
std::map<std::string, std::string> trajectory_keys(const std::string& config) {
  static const std::set<std::string> free = {"t-end", "threads", "quiet", "resume", "checkpoint-every",
                                             "overwrite", "config"};
  std::map<std::string, std::string> keys;
  std::istringstream in(config);
  for (std::string line; std::getline(in, line);) {
    const auto eq = line.find('=');
    if (eq == std::string::npos) continue;
    const std::string key = line.substr(0, eq);
    if (!free.count(key)) keys[key] = line.substr(eq + 1);
  }
  return keys;
}

// Every flag in effect as a config file. Unset optional flags (written as an empty
// string) are left out so that the text parses back to the same options.
std::string config_text_of(const CLI::App& app) {
  std::istringstream in(app.config_to_str(true, false));
  std::string text;
  for (std::string line; std::getline(in, line);)
    if (line.size() < 3 || line.compare(line.size() - 3, 3, "=\"\"") != 0) text += line + "\n";
  return text;
}

}  // namespace

std::optional<int> parse_scene_options(const std::function<void(CLI::App&)>& declare, int argc, char** argv,
                                       const SceneOptions& o, std::string& config_text) {
  CLI::App first;
  declare(first);
  if (auto code = parse_into(first, argc, argv)) return code;
  config_text = config_text_of(first);
  if (!o.resume) return std::nullopt;

  // Parse again on top of the checkpointed run's flags.
  const std::string name = first.get_name();
  std::string stored;
  try {
    stored = read_checkpoint_config(checkpoint_path_for(o.out));
  } catch (const std::exception&) {
    std::fprintf(stderr, "%s: error: --resume: no checkpoint %s\n", name.c_str(), checkpoint_path_for(o.out).c_str());
    return 2;
  }
  const auto file = std::filesystem::temp_directory_path() / ("shaker-resume-" + std::to_string(::getpid()) + ".ini");
  { std::ofstream(file) << stored; }
  std::vector<std::string> args(argv, argv + argc);
  args.insert(args.end(), {"--config", file.string()});
  std::vector<const char*> cargs;
  for (const auto& a : args) cargs.push_back(a.c_str());
  CLI::App second;
  declare(second);
  auto code = parse_into(second, static_cast<int>(cargs.size()), cargs.data());
  std::filesystem::remove(file);
  if (code) return code;
  config_text = config_text_of(second);
  const auto was = trajectory_keys(stored), now = trajectory_keys(config_text);
  for (const auto& [key, value] : now) {
    const auto it = was.find(key);
    if (it == was.end() || it->second != value) {
      std::fprintf(stderr, "%s: error: --resume: --%s %s differs from the checkpointed run's %s\n", name.c_str(),
                   key.c_str(), value.c_str(), it == was.end() ? "(unset)" : it->second.c_str());
      return 2;
    }
  }
  return std::nullopt;
}

}  // namespace shaker
