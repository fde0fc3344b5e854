#include "phase_flags.hpp"

#include <cmath>
#include <string>

#include "common/scene_options.hpp"

namespace shaker {

namespace {
// Disks of unit diameter packed in a triangular lattice: no gas is denser.
constexpr double close_packed_density = 1.1547005383792515;
}  // namespace

void declare_phase_flags(CLI::App& app, PhaseSettings& settings) {
  for (const PhaseFlag& f : phase_flags)
    app.add_option(std::string("--") + f.key, settings.*f.setting, f.help)->capture_default_str();
  app.add_option(std::string("--") + phase_threshold_key, settings.threshold,
                 "phases: density between the phases (default: from the run's own density distribution)");
}

void check_phase_flags(const PhaseSettings& p, double lx) {
  for (const auto& [v, flag] : {std::pair{p.bin_width, "--phase-bin"}, {p.smooth_x, "--phase-smooth-x"},
                                {p.split_window, "--phase-window"}, {p.min_width, "--phase-min-width"}})
    require(std::isfinite(v) && v > 0, std::string(flag) + " " + format_number(v) + " must be positive");
  for (const auto& [v, flag] : {std::pair{p.smooth_t, "--phase-smooth-t"}, {p.persistence, "--phase-persistence"}})
    require(std::isfinite(v) && v >= 0, std::string(flag) + " " + format_number(v) + " must be finite and not negative");
  require(p.bin_width <= lx, "--phase-bin " + format_number(p.bin_width) + " is wider than --lx " + format_number(lx));
  // A bin narrower than a disk holds a disk or none: its density is noise, and the rows
  // grow to lx / bin bins per sample.
  require(p.bin_width >= 1, "--phase-bin " + format_number(p.bin_width) + " is narrower than a disk diameter");
  require_whole_bins(p.bin_width, lx, "--phase-bin", "--lx");
  require(p.smooth_x <= lx,
          "--phase-smooth-x " + format_number(p.smooth_x) + " is wider than --lx " + format_number(lx));
  require(p.min_width <= lx,
          "--phase-min-width " + format_number(p.min_width) + " is wider than --lx " + format_number(lx));
  if (p.threshold)
    require(std::isfinite(*p.threshold) && *p.threshold > 0 && *p.threshold < close_packed_density,
            "--phase-threshold " + format_number(*p.threshold) +
                " must be a positive density below close packing, 2 / sqrt(3) = 1.1547");
}

}  // namespace shaker
