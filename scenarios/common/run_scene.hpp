#pragma once
// Runs a configured engine with a tuple of observers to t_end: samples, progress, output,
// summary. Shared by every scenario executable, so they all report the same names.
#include <atomic>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <tuple>
#include <vector>

#include "progress.hpp"
#include "scene_options.hpp"
#include "shaker/io/checkpoint.hpp"
#include "shaker/io/run_output.hpp"
#include "shaker/observe/sample_view.hpp"
#include "shaker/sim/pair_needs.hpp"
#include "shaker/sim/phase_timer.hpp"
#include "shaker/util/digest.hpp"

namespace shaker {

// The pair tallies a tuple of observers needs, for the engine's template argument.
template <class Tuple>
struct PairNeedsOf;
template <class... Obs>
struct PairNeedsOf<std::tuple<Obs...>> {
  static constexpr PairNeeds value = (PairNeeds{} | ... | Obs::pair_needs);
};

template <class Obs>
constexpr bool samples_field() {
  if constexpr (requires { Obs::field_cadence; }) return Obs::field_cadence;
  return false;
}

// Set by SIGINT / SIGTERM: the run stops at the next sample and keeps its .partial file.
inline std::atomic<bool> stop_requested{false};

inline void install_stop_handlers() {
  auto handler = [](int) { stop_requested = true; };
  std::signal(SIGINT, handler);
  std::signal(SIGTERM, handler);
}

struct RunResult {
  bool completed = false;
  Summary summary;
};

// The time-stepped engine counts steps and keeps phase timers; the event-driven one
// counts events.
template <class Engine>
constexpr bool is_time_stepped = requires(const Engine& e) { e.phase_times(); };

// Work done so far: particle-steps (time-stepped) or events (event-driven).
template <class Engine>
double work_done(const Engine& e) {
  if constexpr (is_time_stepped<Engine>)
    return double(e.steps()) * e.particles().size();
  else
    return double(e.events());
}

template <class Engine, class... Obs>
void save_checkpoint(const std::string& config, const Engine& engine, const std::tuple<Obs...>& observers,
                     RunOutput& out) {
  out.flush();
  write_checkpoint(checkpoint_path_for(out.path()), config, out.row_counts(), [&](hid_t file) {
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
      h5::Handle g = h5::group(checkpoint, std::string("/observers/") + std::decay_t<decltype(ob)>::name);
      ob.load(g.get(), out);
    };
    (one(obs), ...);
  }, observers);
}

// Runs to o.t_end. A run that continues a checkpoint (`resumed`) does not repeat the
// sample taken at the checkpoint. Checkpoints every o.checkpoint_every wall seconds and
// when stopped by a signal.
template <class Engine, class... Obs>
RunResult run_scene(const SceneOptions& o, const std::string& config, Engine& engine, std::tuple<Obs...>& observers,
                    RunOutput& out, bool resumed) {
  // Samples fall on the grids k * sample_every and k * rho_every; both engines advance to
  // a time, the DEM to the nearest step.
  const double tol = 1e-9 * std::max(1.0, o.t_end);
  const auto next_index = [&](double interval) {
    return static_cast<std::uint64_t>(std::floor(engine.time() / interval + 1e-9)) + 1;
  };
  std::uint64_t next_thermo = next_index(o.sample_every), next_field = next_index(o.rho_every);
  const auto in_window = [&] { return engine.time() >= o.t_equil - tol; };
  const auto finished = [&] { return engine.time() >= o.t_end - tol; };

  std::vector<double> vx, vy;
  auto view = [&]() {
    engine.synchronized_velocities(vx, vy);
    return SampleView{engine.particles(), vx, vy, engine.settings().box, engine.ledger(), in_window()};
  };
  auto sample = [&](bool thermo, bool field) {
    const SampleView v = view();
    if (thermo) out.append("time", engine.time());
    std::apply([&](auto&... obs) {
      auto one = [&](auto& ob) {
        if (samples_field<std::decay_t<decltype(ob)>>() ? field : thermo) ob.sample(v, out);
      };
      (one(obs), ...);
    }, observers);
  };

  Progress progress(o.t_end, is_time_stepped<Engine> ? "particle-steps" : "events", o.quiet);
  const double start_work = work_done(engine);
  const auto start_collisions = engine.ledger().pairs.contacts_begun;
  if (!resumed) sample(true, true);
  double last_checkpoint = 0;
  while (!finished() && !stop_requested) {
    const double t_thermo = next_thermo * o.sample_every, t_field = next_field * o.rho_every;
    const double t_next = std::min({o.t_end, t_thermo, t_field});
    engine.advance_to(t_next);
    const bool thermo = t_next == t_thermo || t_next == o.t_end;
    const bool field = t_next == t_field;
    if (t_next == t_thermo) ++next_thermo;
    if (field) ++next_field;
    sample(thermo, field);
    out.flush_if_due();
    progress.update(engine.time(), work_done(engine) - start_work,
                    engine.ledger().pairs.contacts_begun - start_collisions);
    if (o.checkpoint_every > 0 && progress.elapsed() - last_checkpoint >= o.checkpoint_every) {
      save_checkpoint(config, engine, observers, out);
      last_checkpoint = progress.elapsed();
    }
  }
  progress.done();

  RunResult result;
  result.completed = finished();
  if (!result.completed) {
    save_checkpoint(config, engine, observers, out);
    return result;
  }
  const double wall = progress.elapsed();
  const auto& l = engine.ledger();
  Summary& s = result.summary;
  s.add("simulated time", engine.time());
  if constexpr (is_time_stepped<Engine>) s.add("steps", static_cast<double>(l.steps));
  const SampleView v = view();
  std::apply([&](auto&... obs) { (obs.summarize(v, s), ...); }, observers);
  std::apply([&](auto&... obs) {
    auto write = [&](auto& ob) {
      if constexpr (requires { ob.write(v, out); }) ob.write(v, out);
    };
    (write(obs), ...);
  }, observers);
  const double work = work_done(engine) - start_work;
  s.add("wall seconds", wall);
  s.add("collisions/s", (l.pairs.contacts_begun - start_collisions) / wall);
  s.add("wall seconds per time unit", wall / (engine.time() > 0 ? engine.time() : 1));
  if constexpr (is_time_stepped<Engine>) {
    s.add("neighbor builds", static_cast<double>(l.neighbor_builds));
    s.add("particle-steps/s", work / wall);
    const PhaseTimes& t = engine.phase_times();
    s.add("seconds integrate", t.integrate);
    s.add("seconds walls", t.walls);
    s.add("seconds neighbors", t.neighbors);
    s.add("seconds forces", t.forces);
  } else {
    s.add("events", static_cast<double>(engine.events()));
    s.add("events/s", work / wall);
    s.add("collisions made elastic", static_cast<double>(engine.collisions_made_elastic()));
    s.add("memory bytes per particle", double(engine.memory_bytes()) / engine.particles().size());
  }
  s.add("state digest", hex_digest(state_digest(engine.particles(), engine.settings().box, l.steps)));
  h5::Handle g = out.group("/summary");
  s.write(g.get());
  return result;
}

}  // namespace shaker
