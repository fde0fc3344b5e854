#include "live_run.hpp"

#include <tbb/global_control.h>
#include <tbb/info.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <optional>

#include "command_line.hpp"
#include "common/box_effects.hpp"
#include "common/box_scene.hpp"
#include "phases/phase_scene.hpp"
#include "stop_handlers.hpp"

namespace shaker::python {

namespace {

template <class Engine, class Observers>
class BoxRunOf final : public LiveRun {
 public:
  BoxRunOf(const SceneOptions& o, const std::string& config, RunFiles files, Observers observers,
           std::unique_ptr<Engine> engine, std::unique_ptr<RunOutput> out)
      : files_(std::move(files)),
        observers_(std::move(observers)),
        engine_(std::move(engine)),
        out_(std::move(out)),
        started_(o.resume) {
    options_ = o;
    config_ = config;
    output_ = files_.out();
  }

  void advance_to(double t, const std::function<void(double)>& after_sample) override {
    if (completed_) throw std::invalid_argument("the run has completed at t = " + format_number(engine_->time()));
    if (!std::isfinite(t)) throw std::invalid_argument("t " + format_number(t) + " is not a finite time");
    if (t > options_.t_end)
      throw std::invalid_argument("t " + format_number(t) + " is past the run's --t-end " +
                                  format_number(options_.t_end));
    if (t <= engine_->time()) return;
    SceneOptions o = options_;
    const bool to_end = t >= options_.t_end;
    if (!to_end) o.stop_at = t;
    const int threads = o.threads > 0 ? o.threads : tbb::info::default_concurrency();
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
    StopHandlers handlers;
    last_ = run_scene(o, config_, *engine_, observers_, *out_, started_, after_sample);
    started_ = true;
    const bool signalled = handlers.signalled();
    if (last_.end == RunEnd::failed) throw std::runtime_error(last_.error);
    if (last_.end == RunEnd::completed) {
      completed_ = true;
      std::filesystem::remove(files_.checkpoint());
    } else if (signalled) {
      throw RunInterrupted();
    }
  }

  double time() const override { return engine_->time(); }
  std::uint64_t steps() const override { return engine_->ledger().steps; }
  std::uint64_t events() const override {
    if constexpr (is_time_stepped<Engine>)
      return 0;
    else
      return engine_->events();
  }
  std::uint64_t collisions() const override { return engine_->ledger().pairs.contacts_begun; }
  std::uint64_t wall_hits() const override {
    return engine_->ledger().bottom_wall_hits + engine_->ledger().top_wall_hits;
  }
  std::size_t size() const override { return engine_->particles().size(); }

  void state(std::vector<double>& x, std::vector<double>& y, std::vector<double>& vx,
             std::vector<double>& vy) const override {
    std::vector<double> sync_vx, sync_vy;
    engine_->synchronized_velocities(sync_vx, sync_vy);
    const Particles& p = engine_->particles();
    for (auto* a : {&x, &y, &vx, &vy}) a->assign(p.size(), 0.0);
    for (std::size_t i = 0; i < p.size(); ++i) {
      const std::size_t k = p.id[i];
      x[k] = p.x[i], y[k] = p.y[i], vx[k] = sync_vx[i], vy[k] = sync_vy[i];
    }
  }

  Summary summary() override {
    if (!last_.summary.entries.empty()) return last_.summary;
    // Not advanced yet: the summary of the run as it starts.
    std::vector<double> vx, vy;
    engine_->synchronized_velocities(vx, vy);
    const SampleView v{engine_->particles(), vx, vy, engine_->settings().box, engine_->ledger(), false};
    return summarize_run(*engine_, observers_, v, 0, 0, 0, 0);
  }
  const std::vector<std::string>& warnings() const override { return last_.warnings; }

  std::vector<ObserverOutputs> observers() const override {
    return std::apply(
        [](const auto&... obs) {
          const auto one = [](const auto& ob) {
            using Obs = std::decay_t<decltype(ob)>;
            return ObserverOutputs{Obs::name, std::vector<std::string>(Obs::outputs.begin(), Obs::outputs.end())};
          };
          return std::vector<ObserverOutputs>{one(obs)...};
        },
        observers_);
  }

  std::vector<std::string> series_names() override {
    std::vector<std::string> names;
    for (const auto& [path, rows] : out_->row_counts())
      if (path.starts_with("/timeseries/")) names.push_back(path.substr(12));
    return names;
  }
  std::vector<std::pair<std::string, int>> datasets() override {
    if (completed_) throw std::invalid_argument("the run has completed; read its file with shaker.open");
    out_->flush();
    return h5::datasets(out_->file());
  }
  std::vector<double> dataset(const std::string& path) override {
    return h5::read_doubles(readable(path), path);
  }
  h5::Rows rows(const std::string& path) override { return h5::read_double_rows(readable(path), path); }


 private:
  // The output, flushed, where it holds `path`.
  hid_t readable(const std::string& path) {
    if (!completed_) out_->flush();
    if (completed_ || !h5::exists(out_->file(), path))
      throw std::invalid_argument(path + (completed_ ? ": the run has completed; read its file with shaker.open"
                                                     : " is not in the run's output (yet)"));
    return out_->file();
  }

  RunFiles files_;
  Observers observers_;
  std::unique_ptr<Engine> engine_;
  std::unique_ptr<RunOutput> out_;
  bool started_;
  RunResult last_;
};

}  // namespace

namespace {

// The names of a tuple of observers.
template <class Observers>
std::vector<std::string> names_of(const Observers& observers) {
  return std::apply([](const auto&... obs) { return std::vector<std::string>{std::decay_t<decltype(obs)>::name...}; },
                    observers);
}

bool holds_all(const std::vector<std::string>& set, const std::vector<std::string>& names) {
  return std::ranges::all_of(names, [&](const std::string& n) { return std::ranges::find(set, n) != set.end(); });
}

// Whether the set without the pair-tally observers (`lean`) runs rather than the scene's
// own (`full`): for a fresh run, when names are asked for and it holds them all; for a
// continued one, when its checkpoint saved no other observer (a run keeps its set).
bool runs_lean(const SceneOptions& o, const std::vector<std::string>& full, const std::vector<std::string>& lean,
               const std::vector<std::string>& asked) {
  const auto listed = [](const std::vector<std::string>& names) {
    std::string text;
    for (const std::string& n : names) text += (text.empty() ? "" : ", ") + n;
    return text;
  };
  for (const std::string& name : asked)
    if (!holds_all(full, {name}))
      throw std::invalid_argument("observers: " + name + " is not one of this scene's: " + listed(full));
  if (!o.resume) return !asked.empty() && holds_all(lean, asked);
  const LoadedCheckpoint saved = read_checkpoint(checkpoint_path_for(RunFiles::resolve(o.out)));
  const bool saved_lean = std::ranges::none_of(full, [&](const std::string& name) {
    return !holds_all(lean, {name}) && h5::exists(saved.file.id(), "/observers/" + name);
  });
  if (saved_lean && !holds_all(lean, asked))
    throw std::invalid_argument("observers: the stopped run was made with " + listed(lean) + " only");
  return saved_lean;
}

// The run of `o` with `observers`, its output claimed, its engine started or continued.
template <class Observers>
std::unique_ptr<LiveRun> start_live(const std::string& program, const SceneOptions& o, const std::string& config,
                                    Observers observers, const std::optional<UniformGravity>& gravity) {
  if (o.check) throw std::invalid_argument("--check: a Simulation checks its flags when it is made; leave it out");
  RunFiles files = RunFiles::claim(o.out, o.resume, o.overwrite);
  return start_box_engine(program, o, config, observers, files, gravity,
                          [&](auto engine, auto out) -> std::unique_ptr<LiveRun> {
                            using Engine = typename decltype(engine)::element_type;
                            return std::make_unique<BoxRunOf<Engine, Observers>>(
                                o, config, std::move(files), std::move(observers), std::move(engine), std::move(out));
                          });
}

// The run with the `full` or the `lean` observers, as runs_lean chooses for `asked`.
template <class Full, class Lean>
std::unique_ptr<LiveRun> start_observed(const std::string& program, const SceneOptions& o, const std::string& config,
                                        Full full, Lean lean, const std::optional<UniformGravity>& gravity,
                                        const std::vector<std::string>& asked) {
  if (runs_lean(o, names_of(full), names_of(lean), asked))
    return start_live(program, o, config, std::move(lean), gravity);
  return start_live(program, o, config, std::move(full), gravity);
}

}  // namespace

std::unique_ptr<LiveRun> start_run(const std::string& scene, const std::vector<std::string>& flags,
                                   const std::vector<std::string>& observers) {
  SceneOptions o;
  std::string config;
  if (scene == "box") {
    BoxEffects effects;
    const std::string program = "shaker-box";
    CommandLine line(program, flags);
    const auto declare = scene_declaration(program, program, o, [&](CLI::App& app) { effects.declare(app); }, {});
    if (read_scene_options(declare, line.argc(), line.argv.data(), o, config)) return nullptr;
    validate(o);
    return start_observed(program, o, config, box_observers(o, effects), box_observers_without_pair_tallies(o, effects),
                          effects.checked(o), observers);
  }
  const PhaseScene& phase = phase_scene(scene);
  PhaseFlags f;
  CommandLine line(phase.program, flags);
  const auto declare = scene_declaration(phase.program, phase.description, o,
                                         [&](CLI::App& app) { declare_phase_scene_flags(app, f); }, phase.presets);
  if (read_scene_options(declare, line.argc(), line.argv.data(), o, config, phase.presets)) return nullptr;
  validate(o);
  check_phase_scene(f, o);
  if (f.ensemble.members != 0)
    throw std::invalid_argument("--ensemble " + std::to_string(f.ensemble.members) +
                                ": an ensemble runs its members as processes; run it with " + phase.program +
                                " (or a loop of Simulations over seeds)");
  return start_observed(phase.program, o, config, box_observers(o, f.effects, PhaseObserver{f.phases}),
                        box_observers_without_pair_tallies(o, f.effects, PhaseObserver{f.phases}), f.effects.checked(o),
                        observers);
}

}  // namespace shaker::python
