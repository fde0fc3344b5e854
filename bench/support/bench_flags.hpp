#pragma once
// The command-line flags the benchmarks share (--n, --n0, --threads, --particle-steps,
// --repeat, --t-relax, --cache, --json, and the contact settings --tc,
// --steps-per-contact, --skin), their values and their checks. A benchmark sets
// the defaults it wants and which of the flags it takes, adds them to its CLI::App, adds
// its own flags after them, and parses with parse_bench_flags().
#include <CLI/CLI.hpp>

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "common/scene_options.hpp"

namespace shaker::bench {

struct BenchFlags {
  // How many values a flag takes: not at all (absent), one, or a list.
  enum Count { absent, one, list };
  struct Takes {
    Count n = list, n0 = list, threads = list;
    bool particle_steps = true, cache = true;
    bool contact = false;  // --tc, --steps-per-contact, --skin
  };
  Takes takes;

  std::vector<std::size_t> n{15360, 153600};  // --n: particle counts (Lx = N / (n0 Ly))
  std::size_t n_multiple_of = 1;              // every --n must be a multiple of this
  // --n0: global densities N / (Lx Ly). Without the flag a benchmark runs at shaker-box's
  // default, which --n's help names.
  std::vector<double> n0{SceneOptions::default_density};
  std::vector<int> threads{1};     // --threads
  std::string threads_help;        // empty: "threads" or "thread counts"
  double particle_steps = 1e8;     // --particle-steps: work per measurement
  int repeat = 3;                  // --repeat: medians over this many runs
  double t_relax = 600;            // --t-relax: relaxation of the starting state
  std::string cache;               // --cache: directory of relaxed starting states
  std::string json;                // --json: the JSON report, empty: none
  // The contact settings, as shaker-box's: --tc, --steps-per-contact (t_c / dt), --skin.
  double tc = SceneOptions{}.tc;
  double steps_per_contact = SceneOptions{}.steps_per_contact;
  double skin = SceneOptions{}.skin;

  // Adds the flags `takes` names, in the order above, with their defaults shown.
  void add_to(CLI::App& app);
  // The first bad value as one line naming it ("--n 1000 is not a multiple of 1536"), or
  // nothing.
  std::optional<std::string> error() const;
};

// Parses the command line into `app` (whose flags include `flags`'): the exit status to
// return when the program should stop (0 after --help; 2 after a command line CLI11
// refuses or a bad value of a shared flag, with one line "<program>: <message>" on
// stderr), or nothing when the benchmark should run.
std::optional<int> parse_bench_flags(CLI::App& app, const BenchFlags& flags, int argc, char** argv);

}  // namespace shaker::bench
