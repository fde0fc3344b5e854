#pragma once
// The flags every scenario executable shares (so scripts can rely on them), their
// validation, and how they become engine settings.
#include <CLI/CLI.hpp>

#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "scene_preset.hpp"
#include "shaker/contact/contact_law_registry.hpp"
#include "shaker/contact/restitution_calibration.hpp"
#include "shaker/effects/body_force.hpp"
#include "shaker/init/initial_state.hpp"
#include "shaker/neighbor/neighbor_list.hpp"
#include "shaker/state/box.hpp"
#include "shaker/walls/wall_rule_registry.hpp"

namespace shaker {

// What every scene shares: the engine and its contact law, the run's times, numerics and
// output. A scene of another geometry would reuse these and declare its own box.
struct RunOptions {
  // Engine: the soft-disk DEM or the event-driven hard-disk reference.
  std::string engine = "dem";
  double tc_model_time = 1e-5;  // event-driven: TC model time
  // Contact law. t_c = 0.02 with 20 steps per contact is the cheapest setting that the
  // accuracy-against-cost sweep (tools/accuracy_cost.py, bench/README.md) puts within 1%
  // of the hard-disk reference on p_xx and the mean temperature in the paper's tall box
  // (fit bound with 2 sigma: 0.5%); the deviation grows linearly in t_c.
  double q = 0.02;
  double tc = 0.02;
  double steps_per_contact = 20;
  // The DEM's contact law, by its registered name (contact/contact_law_registry.hpp).
  std::string contact_law = "linear";
  // Times.
  double t_end = 2000;
  double t_equil = 500;
  double sample_every = 1;
  // Numerics.
  double skin = 0.3;
  bool adapt_skin = true;  // each build chooses the next skin (neighbor/adaptive_skin.hpp)
  std::string neighbor = "cells";
  int reorder_every = 10;
  std::uint64_t seed = 1;
  int threads = 0;  // 0: all cores
  // Output.
  std::string out;
  bool overwrite = false;
  bool quiet = false;
  bool resume = false;
  bool check = false;             // --check: validate, then exit without running
  double checkpoint_every = 600;  // wall seconds
  std::optional<double> stop_at;  // stop as a signal would once the simulated time reaches it
  std::string preset;             // a scene's named run (scene_preset.hpp); empty where a scene has none

  NeighborMethod neighbor_method() const;
};

// What the paper's box adds: a periodic channel of Lx x Ly between a bottom wall that
// drives the gas and an elastic top, its population, and the fields sampled across it.
struct BoxOptions {
  // Population: --n or --n0 (default n0 = 0.15, the paper's density). The default box
  // (A = 2) is the smallest that shows the paper's profiles with many threads' worth of disks.
  std::optional<std::size_t> n;
  std::optional<double> n0;
  double lx = 200, ly = 100;
  // Walls.
  std::string bottom_wall = "thermal";  // a rule of walls/wall_rule_registry.hpp
  double wall_temperature = 1;          // thermal
  double vibration_speed = 1;           // vibrating: A w
  double vibration_frequency = 10;      // vibrating: w
  double initial_temperature = 1;
  // A planted bubble (init/initial_state.hpp): width 0, none. With --n0, n0 stays the
  // density of the gas around it (N counts the band's disks on top); with --n, the N
  // disks are shared out.
  double nucleus = 0;
  double nucleus_density = 0.3;
  // --initial-state: the starting disks read from this file (init/state_file.hpp) instead
  // of drawn from the seed; their count, set once the flags are read (from the file, or
  // from a continued run's checkpoint), is then the run's N.
  std::string initial_state_file;
  std::optional<std::size_t> initial_state_count;
  // Fields across the box.
  double rho_every = 10;
  double rho_bin = 4;
  double profile_bin = 1;

  static constexpr double default_density = 0.15;
  std::size_t particle_count() const;
  double density() const { return particle_count() / (lx * ly); }
  Box box() const { return {lx, ly, false}; }
  // The temperature scale the bottom wall drives the gas to (0 for an elastic wall): the
  // watchdog's and the contact checks' measure of the speeds to expect.
  double driving_temperature() const;
};

// A box scene's options: the run's and the box's.
struct SceneOptions : RunOptions, BoxOptions {
  // The bottom wall's parameters, for its rule (walls/wall_rule_registry.hpp).
  WallParameters bottom_wall_parameters() const;
  // The contact law's spec; hard-disk matching covers the fastest expected impacts.
  ContactSpec contact() const;
  // The fresh start's disks, when drawn from the seed.
  InitialStateSpec initial_state_spec() const {
    return {particle_count(), initial_temperature, seed, {nucleus, nucleus_density}};
  }
  // The fresh start's disks: drawn from the seed, or read from --initial-state and checked
  // (in the box, no overlap deeper than the contact law's at the fastest expected impact;
  // none for the hard disks). Throws std::invalid_argument naming the file and the disk.
  Particles initial_particles() const;
  // The relative normal speed of the fastest impacts this run expects (fastest_impact_speed
  // thermal speeds of the hotter of the wall's drive and the initial gas).
  double fastest_expected_impact() const;
};

// Registers the shared flags (the run's, then the box's) on `app`, with defaults, units
// and a --config file option.
void add_run_options(CLI::App& app, RunOptions& o);
// The engine and its numerics: --engine, --tc-model-time, --tc, --steps-per-contact,
// --contact-law (part of add_run_options; shaker-eos takes these alone).
void add_engine_options(CLI::App& app, RunOptions& o);
// --contact-law, from the registered laws; --contact-model and "plain" are its older
// spellings (of --contact-law and "linear"), which older runs' records and scripts hold.
void add_contact_law_option(CLI::App& app, std::string& law);
void add_box_options(CLI::App& app, BoxOptions& o);
void add_scene_options(CLI::App& app, SceneOptions& o);

// Throws std::invalid_argument with a one-line message naming the offending value and the
// flag to change. One check of both parts: the engine's limits depend on the box (the
// narrowest box a neighbor list supports, a step shorter than the gap to the walls). Every numeric value must be finite; the box must fit in this machine's
// memory, its disks in the 32-bit ids; the window after t_equil must hold a sample before
// t_end; the contact time must keep the largest expected overlap below
// max_expected_overlap; the chosen engine must be able to run the box.
void validate(const SceneOptions& o);

// The relative normal speed of the fastest impacts a run is expected to see, in units of
// sqrt(T): two disks leaving the thermal wall head-on, each in the far tail (4 thermal
// speeds) of the flux-weighted Maxwellian.
inline constexpr double fastest_impact_speed = 4;
// The largest overlap (in diameters) the contact time may give at that speed,
// t_c v / pi for the linear spring. Past half a diameter a third disk can be pushed into the
// pair and the soft-disk model no longer stands for hard grains.
inline constexpr double max_expected_overlap = 0.5;

// Shortest decimal text of v, as the messages print numbers.
std::string format_number(double v);

// Throws std::invalid_argument(message) unless ok: the programs' one-line refusals.
void require(bool ok, const std::string& message);

// Bins along the periodic x must tile the box: a width that does not divide `length`
// would silently become lx / round(lx / width). Refuses it, naming the two nearest widths
// that do.
void require_whole_bins(double width, double length, const std::string& flag, const std::string& length_flag);

// The --gravity gx gy of a scene (empty: none), refused unless finite and at most
// max_gravity in size.
std::optional<UniformGravity> gravity_of(const std::vector<double>& flag);
// --snapshot-every: finite, not negative, and a whole number of --rho-every intervals
// (snapshots are taken at the field samples; another interval would silently become the
// next multiple).
void check_snapshot_every(double snapshot_every, double rho_every);

// m g sigma = 1000 T_wall: the gas lies in a layer a thousandth of a diameter thick, a
// heap pressed far beyond what either engine models (soft contacts overlap, hard ones
// collapse into TC bursts).
inline constexpr double max_gravity = 1e3;

// Parses argv into the options registered on `app`. Returns an exit code if the program
// should stop (help, or a bad flag, reported on one line), or nullopt to go on. With
// --resume, the flags of the checkpointed run are the defaults, and only the flags that
// do not change the trajectory (--t-end, --threads, --quiet, --checkpoint-every, --stop-at, --overwrite) may
// differ from them; a flag the checkpointed run did not have must be at its default. Otherwise, where the scene has `presets`, the flags of the preset
// o.preset names are the defaults. `config_text` receives the flags in effect.
std::optional<int> parse_scene_options(const std::function<void(CLI::App&)>& declare, int argc, char** argv,
                                       SceneOptions& o, std::string& config_text,
                                       const std::vector<ScenePreset>& presets = {});

// A command line refused while it was read: what is wrong (one line, without the
// program's name) and the exit status that says it (2: the flags cannot be read, 1: a
// resumed run's flags do not fit its checkpoint).
struct FlagsRefused : std::invalid_argument {
  FlagsRefused(std::string program_, const std::string& what, int status_)
      : std::invalid_argument(what), program(std::move(program_)), status(status_) {}
  std::string program;
  int status;
};

// parse_scene_options for a caller that says the refusal itself (the Python module):
// throws FlagsRefused instead of printing it; --help still prints and returns 0.
std::optional<int> read_scene_options(const std::function<void(CLI::App&)>& declare, int argc, char** argv,
                                      SceneOptions& o, std::string& config_text,
                                      const std::vector<ScenePreset>& presets = {});

// The key=value lines of a config text that set the trajectory (all but --t-end,
// --threads, --quiet, --resume, --checkpoint-every, --overwrite, --config, --stop-at,
// --out):
// key -> (value as written, value as compared: numbers by value, so that 200.0 is 200).
std::map<std::string, std::pair<std::string, std::string>> trajectory_keys(const std::string& config);
std::string canonical_value(const std::string& text);

}  // namespace shaker
