#pragma once
// The phase observer's flags (--phase-*), shared by the scenes that run it online and by
// shaker-phases, which runs it again over a finished run's rho(x, t): one table of
// flag, setting and help, so that both speak the same names and a run's recorded config
// gives shaker-phases its defaults.
#include <CLI/CLI.hpp>

#include <optional>

#include "shaker/observe/phase_observer.hpp"

namespace shaker {

struct PhaseFlag {
  const char* key;  // the flag without its dashes, as a config file names it
  double PhaseSettings::*setting;
  const char* help;
};

inline constexpr PhaseFlag phase_flags[] = {
    {"phase-bin", &PhaseSettings::bin_width, "phases: bin width of rho(x) [sigma]"},
    {"phase-smooth-x", &PhaseSettings::smooth_x, "phases: smoothing length along x [sigma]"},
    {"phase-smooth-t", &PhaseSettings::smooth_t, "phases: smoothing time (exponential mean; 0: none)"},
    {"phase-window", &PhaseSettings::split_window,
     "phases: the rows of this last stretch of time set the threshold between the phases"},
    {"phase-persistence", &PhaseSettings::persistence, "phases: a region counts once it has lived this long"},
    {"phase-min-width", &PhaseSettings::min_width, "phases: narrowest region that counts [sigma]"},
};
inline constexpr const char* phase_threshold_key = "phase-threshold";

// Declares the --phase-* flags on `settings` (its values as the defaults) and
// --phase-threshold on settings.threshold.
void declare_phase_flags(CLI::App& app, PhaseSettings& settings);

// Throws std::invalid_argument naming the flag and its value where a setting cannot be
// used in a box of length lx.
void check_phase_flags(const PhaseSettings& settings, double lx);

}  // namespace shaker
