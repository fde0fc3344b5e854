#pragma once
// A run of a box scene (shaker-box or a phase scene) held in memory and advanced on demand
// (the Python module's Simulation): the scene's own flags, engine, observers, sampling,
// checkpoints and output, so that a run advanced in any steps ends in the state, summary
// and file of the same command run at once.
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "common/run_scene.hpp"
#include "shaker/io/h5_file.hpp"
#include "shaker/io/run_output.hpp"

namespace shaker::python {

// The run stopped by a signal (SIGINT, SIGTERM) during advance_to: it keeps its
// checkpoint, and may be advanced again.
struct RunInterrupted : std::runtime_error {
  explicit RunInterrupted(const std::string& what = "the run was stopped by a signal; it can be advanced again")
      : std::runtime_error(what) {}
};

class LiveRun {
 public:
  virtual ~LiveRun() = default;
  // Runs on to time `t`, sampling on the run's grids and checkpointing as the command
  // does. Before --t-end it stops at t with a checkpoint (as --stop-at t); at --t-end the
  // run completes and its output is moved onto --out. Throws std::invalid_argument for a
  // time past --t-end or a completed run, RunInterrupted at a signal, std::runtime_error
  // when the run fails (its message the command's). `after_sample(time)`, when given, is
  // called after each sample on the way (a progress display).
  virtual void advance_to(double t, const std::function<void(double)>& after_sample = {}) = 0;

  virtual double time() const = 0;
  virtual std::uint64_t steps() const = 0;       // time steps (0 for the event-driven engine)
  virtual std::uint64_t events() const = 0;      // events (0 for the time-stepped engine)
  virtual std::uint64_t collisions() const = 0;  // pair contacts begun
  virtual std::uint64_t wall_hits() const = 0;   // both walls
  virtual std::size_t size() const = 0;
  // The disks' positions and velocities now, by disk id (velocities synchronised to the
  // positions' time).
  virtual void state(std::vector<double>& x, std::vector<double>& y, std::vector<double>& vx,
                     std::vector<double>& vy) const = 0;
  // The summary the command prints, of the run as it is now.
  virtual Summary summary() = 0;
  // The last advance's warnings (the command's `warning:` lines).
  virtual const std::vector<std::string>& warnings() const = 0;
  // The run's observers, in the scene's order: each one's name and the paths of the
  // datasets and groups of the run's file it writes.
  struct ObserverOutputs {
    std::string name;
    std::vector<std::string> outputs;
  };
  virtual std::vector<ObserverOutputs> observers() const = 0;

  // What the run has written so far (docs/output.md), read back from its output: the
  // names of /timeseries, one 1D dataset ("/timeseries/temperature", "/rho_xt/time") and
  // one 2D dataset ("/rho_xt/rho", row after row). Throws std::invalid_argument for a
  // path the run has not written.
  virtual std::vector<std::string> series_names() = 0;
  // Every dataset written so far, by path, with its number of dimensions.
  virtual std::vector<std::pair<std::string, int>> datasets() = 0;
  virtual std::vector<double> dataset(const std::string& path) = 0;
  virtual h5::Rows rows(const std::string& path) = 0;

  // Set (by the Python module, with the GIL held) while advance_to runs with the GIL
  // released: the run is then neither read nor advanced from another thread.
  bool busy = false;

  const SceneOptions& options() const { return options_; }
  const std::string& config() const { return config_; }
  bool completed() const { return completed_; }
  const std::string& output() const { return output_; }

 protected:
  SceneOptions options_;
  std::string config_, output_;
  bool completed_ = false;
};

// The run of `scene` ("box": shaker-box; "bubble", "coarsening", "dense-nucleation",
// "tilted": the phase scenes, with their presets and phase observer) that `flags` (the
// command line less the program) describe, started or, with --resume, continued from its
// checkpoint; the output claimed on --out. Throws FlagsRefused or std::invalid_argument
// with the command's one-line message. --help prints the help and returns nullptr.
//
// `observers`, by name, are those the caller reads; the run gets the fewest of the
// compiled sets that hold them: the scene's own (every observer, as the command), or,
// when none of them reads pair tallies, the set without those observers, whose engine
// accumulates no tallies in its force loop (box_observers_without_pair_tallies). Empty:
// the scene's own, or a continued run's (its checkpoint's). Throws std::invalid_argument
// for a name the scene does not have, and for a continued run that lacks one.
std::unique_ptr<LiveRun> start_run(const std::string& scene, const std::vector<std::string>& flags,
                                   const std::vector<std::string>& observers = {});

}  // namespace shaker::python
