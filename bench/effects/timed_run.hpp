#pragma once
// One timed run of a scene for the effect-cost benchmark: the engine steps with its
// observers sampled at shaker-box's default cadence (thermodynamic observers every
// --sample-every, the density field every --rho-every) into a scratch output file, as in
// the scene executables' loop.
#include <chrono>
#include <cmath>
#include <filesystem>
#include <memory>
#include <tuple>
#include <vector>

#include "common/run_scene.hpp"
#include "common/scene_options.hpp"
#include "shaker/io/run_output.hpp"
#include "shaker/observe/sample_view.hpp"

namespace shaker::bench {

// Particle-steps per second of `steps` steps of `engine`. `scratch` names the output file
// of the observers (unused, and no file made, when there are none); it is removed after.
template <class Engine, class... Obs>
double timed_run(Engine& engine, std::tuple<Obs...> observers, std::uint64_t steps,
                 const std::filesystem::path& scratch) {
  const SceneOptions defaults;
  const double dt = engine.settings().dt;
  const auto every = [&](double interval) { return std::max<std::uint64_t>(1, std::llround(interval / dt)); };
  const std::uint64_t thermo_every = every(defaults.sample_every), field_every = every(defaults.rho_every);
  std::unique_ptr<RunOutput> out;
  if constexpr (sizeof...(Obs) > 0) {
    std::filesystem::remove(scratch.string() + ".partial");
    out = std::make_unique<RunOutput>(scratch.string(), "bench");
  }
  std::vector<double> vx, vy;

  const auto t0 = std::chrono::steady_clock::now();
  for (std::uint64_t k = 1; k <= steps; ++k) {
    engine.step();
    if constexpr (sizeof...(Obs) > 0) {
      const bool thermo = k % thermo_every == 0, field = k % field_every == 0;
      if (!thermo && !field) continue;
      engine.synchronized_velocities(vx, vy);
      const SampleView v{engine.particles(), vx, vy, engine.settings().box, engine.ledger(), true};
      auto one = [&](auto& ob) {
        if (samples_field<std::decay_t<decltype(ob)>>() ? field : thermo) ob.sample(v, *out);
      };
      std::apply([&](auto&... obs) { (one(obs), ...); }, observers);
    }
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (out) {
    const std::string partial = out->partial_path();
    out.reset();
    std::filesystem::remove(partial);
  }
  return double(steps) * engine.particles().size() / wall;
}

}  // namespace shaker::bench
