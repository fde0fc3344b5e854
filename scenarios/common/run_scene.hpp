#pragma once
// Runs a configured engine with a tuple of observers to t_end: samples, progress, output,
// summary. Shared by every scenario executable, so they all report the same names.
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <functional>
#include <limits>
#include <string>
#include <tuple>
#include <vector>

#include "progress.hpp"
#include "scene_options.hpp"
#include "shaker/io/checkpoint.hpp"
#include "shaker/io/run_output.hpp"
#include "shaker/observe/observer.hpp"
#include "shaker/observe/sample_view.hpp"
#include "shaker/sim/engine_interface.hpp"
#include "shaker/sim/pair_needs.hpp"
#include "shaker/sim/phase_timer.hpp"
#include "shaker/sim/watchdog.hpp"
#include "shaker/util/digest.hpp"

namespace shaker {

template <class Obs>
constexpr bool samples_field() {
  if constexpr (requires { Obs::field_cadence; }) return Obs::field_cadence;
  return false;
}

// SIGINT / SIGTERM: the first asks the run to stop (within about a second of wall time,
// with a checkpoint), a second one ends the process at once, keeping the last checkpoint.
// SIGXFSZ is ignored, so that a file size limit is a failed write.
inline std::atomic<int> stop_signals{0};
inline bool stop_requested() { return stop_signals.load(std::memory_order_relaxed) > 0; }

inline void install_stop_handlers() {
  static_assert(std::atomic<int>::is_always_lock_free);
  struct sigaction action {};
  action.sa_handler = [](int) {
    if (stop_signals.fetch_add(1) > 0) {
      static const char message[] = "stopped at once by a second signal; the last checkpoint is kept\n";
      [[maybe_unused]] const auto written = ::write(STDERR_FILENO, message, sizeof message - 1);
      ::_exit(130);
    }
  };
  sigemptyset(&action.sa_mask);
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
  // A file size limit (ulimit -f) would otherwise kill the process at the write that
  // passes it, leaving a .partial and a .lock; ignored, that write fails with EFBIG and
  // takes the failed-write path: one error line and the last checkpoint, or a .failed.
  std::signal(SIGXFSZ, SIG_IGN);
}

enum class RunEnd { completed, stopped, failed };

struct RunResult {
  RunEnd end = RunEnd::failed;
  Summary summary;            // what the run measured, however it ended
  std::string error;          // why it failed
  std::vector<std::string> warnings;  // what the summary's figures need to be read with
  double checkpoint_time = -1;  // simulated time of the newest checkpoint on disk (-1: none)
};

// The time-stepped engine counts steps and keeps phase timers; the event-driven one
// counts events.
template <class Engine>
constexpr bool is_time_stepped = TimeSteppedEngine<Engine>;

// Work done so far: particle-steps (time-stepped) or events (event-driven).
template <class Engine>
double work_done(const Engine& e) {
  if constexpr (is_time_stepped<Engine>)
    return double(e.steps()) * e.particles().size();
  else
    return double(e.events());
}

// The checkpoint carries the run's identity (the .partial's run_id), so that --resume
// never continues one run's output from another run's state.
template <class Engine, class... Obs>
void save_checkpoint(const std::string& config, const Engine& engine, const std::tuple<Obs...>& observers,
                     RunOutput& out, const std::string& run_id) {
  out.keep_for_checkpoint();
  write_checkpoint(checkpoint_path_for(out.path()), config, out.row_counts(), [&](hid_t file) {
    h5::Handle root = h5::group(file, "/");
    h5::set_attribute(root.get(), "run_id", run_id);
    h5::Handle e = h5::group(file, "/engine");
    write_engine_state(e.get(), engine.state());
    std::apply([&](const auto&... obs) {
      auto one = [&](const auto& ob) {
        h5::Handle g = h5::group(file, std::string("/observers/") + std::decay_t<decltype(ob)>::name);
        ob.save(g.get());
      };
      (one(obs), ...);
    }, observers);
  });
}

template <class... Obs>
void load_observers(hid_t checkpoint, std::tuple<Obs...>& observers, RunOutput& out) {
  std::apply([&](auto&... obs) {
    auto one = [&](auto& ob) {
      const std::string group = std::string("/observers/") + std::decay_t<decltype(ob)>::name;
      // A run made with fewer observers (a Python Simulation's observers=) saved none.
      if (!h5::exists(checkpoint, "/observers") || !h5::exists(checkpoint, group))
        throw std::invalid_argument(std::string("the checkpoint holds no state of the observer ") +
                                    std::decay_t<decltype(ob)>::name +
                                    ": its run was made with fewer observers; continue it as it was made");
      h5::Handle g = h5::open_group(checkpoint, group);
      ob.load(g.get(), out);
    };
    (one(obs), ...);
  }, observers);
}

// How close before t a time-stepped engine must not stop, lest it land on t's own step
// and skip the sample due there: two steps (none for the event-driven engine).
template <class Engine>
double step_margin(const Engine& engine) {
  if constexpr (is_time_stepped<Engine>)
    return 2 * engine.settings().dt;
  else
    return 0;
}

// Advances `engine` to time t in slices of about a quarter of a wall second, so that a
// stop request is honoured promptly however long the sampling interval. Returns false if
// it stopped before t. Slicing leaves the trajectory as it is: for both engines
// advance_to(a) then advance_to(b) is advance_to(b).
// `between_slices()` runs after every slice that ends before t (periodic checkpoints
// between distant samples).
template <class Engine, class F>
bool advance_in_slices(Engine& engine, double t, double& slice, F&& between_slices) {
  using Clock = std::chrono::steady_clock;
  for (;;) {
    if (stop_requested()) return false;
    double target = engine.time() + slice < t ? engine.time() + slice : t;
    if (t - target < step_margin(engine)) target = t;
    const auto begin = Clock::now();
    engine.advance_to(target);
    if (target == t) return true;
    const double wall = std::chrono::duration<double>(Clock::now() - begin).count();
    slice *= std::clamp(0.25 / std::max(wall, 1e-4), 0.25, 4.0);
    between_slices();
  }
}

// The summary lines every engine reports, from the state it is in now. `wall`, `work`,
// `collisions` and `advanced` (simulated time) are this invocation's: a resumed run's
// rates are of what it ran, not of the run's whole time over this part's wall seconds.
template <class Engine, class... Obs>
Summary summarize_run(const Engine& engine, std::tuple<Obs...>& observers, const SampleView& v, double wall,
                      double work, std::uint64_t collisions, double advanced) {
  const auto& l = engine.ledger();
  Summary s;
  s.add("simulated time", engine.time());
  if constexpr (is_time_stepped<Engine>) s.add("steps", static_cast<double>(l.steps));
  std::apply([&](auto&... obs) { (obs.summarize(v, s), ...); }, observers);
  s.add("wall seconds", wall);
  s.add("collisions/s", collisions / wall);
  s.add("wall seconds per time unit", wall / (advanced > 0 ? advanced : 1));
  if constexpr (is_time_stepped<Engine>) {
    s.add("neighbor builds", static_cast<double>(l.neighbor_builds));
    s.add("neighbor skin", engine.settings().skin);  // the last list's: the adapted one, or --skin held fixed
    s.add("particle-steps/s", work / wall);
    const PhaseTimes& t = engine.phase_times();
    s.add("seconds integrate", t.integrate);
    s.add("seconds walls", t.walls);
    s.add("seconds neighbors", t.neighbors);
    s.add("seconds forces", t.forces);
    s.add("seconds idle", t.idle);
  } else {
    s.add("events", static_cast<double>(engine.events()));
    s.add("events/s", work / wall);
    s.add("collisions made elastic", static_cast<double>(engine.collisions_made_elastic()));
    s.add("share made elastic", double(engine.collisions_made_elastic()) / double(std::max<std::uint64_t>(1, l.pairs.contacts_begun)));
    s.add("memory bytes per particle", double(engine.memory_bytes()) / engine.particles().size());
  }
  s.add("state digest", hex_digest(state_digest(engine.particles(), engine.settings().box, l.steps)));
  return s;
}

// Above this share of collisions made elastic by the TC model, a run warns that its
// figures are no longer those of plain inelastic hard disks.
inline constexpr double max_share_made_elastic = 1e-3;

// Runs to o.t_end: the time-stepped engine ends at the first step at or after t_end, the
// event-driven one at t_end. A run that continues a checkpoint (`resumed`) does not
// repeat the sample taken at the checkpoint. Checkpoints every o.checkpoint_every wall
// seconds and when stopped (a signal, or o.stop_at). A completed run's output is finished
// (renamed into place); a stopped one keeps its .partial and checkpoint; a failed one
// (an engine error, a failed write) keeps the newest checkpoint written before the
// failure. The summary is computed however the run ended. `after_sample(t)`, when given, is
// called after every sample but the last (a caller's own progress display).
template <RunnableEngine Engine, Observer... Obs>
  requires(TimeSteppedEngine<Engine> || EventDrivenEngine<Engine>)
RunResult run_scene(const SceneOptions& o, const std::string& config, Engine& engine, std::tuple<Obs...>& observers,
                    RunOutput& out, bool resumed, const std::function<void(double)>& after_sample = {}) {
  // Samples fall on the grids k * sample_every and k * rho_every, at the first step at or
  // after each grid time.
  const double tol = 1e-9 * std::max(1.0, o.t_end);
  const auto next_index = [&](double interval) {
    return static_cast<std::uint64_t>(std::floor(engine.time() / interval + 1e-9)) + 1;
  };
  std::uint64_t next_thermo = next_index(o.sample_every), next_field = next_index(o.rho_every);
  const auto in_window = [&] { return engine.time() >= o.t_equil - tol; };
  // A stop time the run has passed (a resumed run's own stop) does not stop it again.
  const double stop_at =
      o.stop_at && *o.stop_at > engine.time() ? *o.stop_at : std::numeric_limits<double>::infinity();
  const std::string run_id = out.run_id();

  std::vector<double> vx, vy;
  auto view = [&]() {
    engine.synchronized_velocities(vx, vy);
    return SampleView{engine.particles(), vx, vy, engine.settings().box, engine.ledger(), in_window()};
  };
  Watchdog watchdog(std::max(o.driving_temperature(), o.initial_temperature));
  const auto watch = [&](const SampleView& v) {
    const std::uint64_t count = is_time_stepped<Engine> ? engine.ledger().steps : work_done(engine);
    watchdog.check_state(v.particles, v.vx, v.vy,
                         watchdog_where(count, engine.time(), is_time_stepped<Engine> ? "step" : "event"));
    if constexpr (!is_time_stepped<Engine>) watchdog.check_event_rate(count, engine.time(), v.particles.size());
  };
  auto sample = [&](bool thermo, bool field) {
    const SampleView v = view();
    watch(v);
    if (thermo) out.append("time", engine.time());
    std::apply([&](auto&... obs) {
      auto one = [&](auto& ob) {
        if (samples_field<std::decay_t<decltype(ob)>>() ? field : thermo) ob.sample(v, out);
      };
      (one(obs), ...);
    }, observers);
  };

  RunResult result;
  if (resumed) result.checkpoint_time = engine.time();
  const double start_work = work_done(engine), start_time = engine.time();
  Progress progress(start_time, o.t_end, is_time_stepped<Engine> ? "particle-steps" : "events", o.quiet);
  const auto start_collisions = engine.ledger().pairs.contacts_begun;
  const auto checkpoint = [&] {
    save_checkpoint(config, engine, observers, out, run_id);
    result.checkpoint_time = engine.time();
  };
  double last_checkpoint = 0;
  const auto checkpoint_if_due = [&] {
    if (o.checkpoint_every > 0 && progress.elapsed() - last_checkpoint >= o.checkpoint_every) {
      checkpoint();
      last_checkpoint = progress.elapsed();
    }
  };
  const auto between_slices = [&] {
    watch(view());
    checkpoint_if_due();
  };
  if (resumed && engine.time() >= o.t_end - tol)
    throw std::invalid_argument("--t-end " + format_number(o.t_end) + " is not after the stopped run's time " +
                                format_number(engine.time()));
  try {
    if (!resumed) sample(true, true);
    double slice = 1e-3;
    result.end = RunEnd::stopped;
    for (;;) {
      const double t_thermo = next_thermo * o.sample_every, t_field = next_field * o.rho_every;
      const double t_sample = std::min({o.t_end, t_thermo, t_field});
      // A stop due within two steps of a sample comes right after that sample.
      if (engine.time() >= stop_at) break;
      if (stop_at < t_sample - step_margin(engine)) {
        advance_in_slices(engine, stop_at, slice, between_slices);
        break;
      }
      if (!advance_in_slices(engine, t_sample, slice, between_slices)) break;
      const bool thermo = t_sample == t_thermo || t_sample == o.t_end;
      const bool field = t_sample == t_field;
      if (t_sample == t_thermo) ++next_thermo;
      if (field) ++next_field;
      sample(thermo, field);
      if (t_sample == o.t_end) {
        result.end = RunEnd::completed;
        break;
      }
      out.flush_if_due();
      progress.update(engine.time(), work_done(engine) - start_work,
                      engine.ledger().pairs.contacts_begun - start_collisions);
      if (after_sample) after_sample(engine.time());
      checkpoint_if_due();
    }
    progress.done();
    if (result.end == RunEnd::stopped) checkpoint();
  } catch (const std::exception& e) {
    progress.done();
    result.end = RunEnd::failed;
    result.error = e.what();
  }

  const SampleView v = view();
  result.summary = summarize_run(engine, observers, v, progress.elapsed(), work_done(engine) - start_work,
                                 engine.ledger().pairs.contacts_begun - start_collisions, engine.time() - start_time);
  if constexpr (!is_time_stepped<Engine>) {
    const double share = double(engine.collisions_made_elastic()) /
                         double(std::max<std::uint64_t>(1, engine.ledger().pairs.contacts_begun));
    if (share > max_share_made_elastic)
      result.warnings.push_back("the TC model made " + format_number(share) +
                                " of the collisions elastic (above " + format_number(max_share_made_elastic) +
                                "): the gas is near inelastic collapse, and its figures are those of the TC model");
  }
  if (result.end != RunEnd::completed) return result;
  try {
    std::apply([&](auto&... obs) {
      auto write = [&](auto& ob) {
        if constexpr (requires { ob.write(v, out); }) ob.write(v, out);
      };
      (write(obs), ...);
    }, observers);
    {
      h5::Handle g = out.group("/summary");
      result.summary.write(g.get());
    }
    out.finish();
  } catch (const std::exception& e) {
    result.end = RunEnd::failed;
    result.error = e.what();
  }
  return result;
}

}  // namespace shaker
