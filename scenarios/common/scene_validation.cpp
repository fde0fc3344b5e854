// The checks of the shared flags (validate) and of the flags several scenes share: every
// value a run cannot take is refused in one line naming the flag.
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "scene_options.hpp"
#include "shaker/ed/cell_grid.hpp"
#include "shaker/util/physical_memory.hpp"

namespace shaker {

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
  if (!o.initial_state_file.empty())
    count_flag = "--initial-state " + o.initial_state_file;
  else if (!o.n && o.nucleus > 0)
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
  const double fastest = o.fastest_expected_impact();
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

}  // namespace shaker
