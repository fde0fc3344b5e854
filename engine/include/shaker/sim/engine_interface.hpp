#pragma once
// What the run loop (scenarios/common/run_scene.hpp) asks of an engine, for both the
// time-stepped DEM and the event-driven reference. The one difference it knows of is what
// counts the work: steps (and phase timers) for the DEM, events for the reference.
#include <concepts>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "shaker/sim/ledger.hpp"
#include "shaker/sim/phase_timer.hpp"
#include "shaker/state/box.hpp"
#include "shaker/state/particles.hpp"

namespace shaker {

template <class E>
concept RunnableEngine = requires(E e, const E& ce, double t, std::vector<double>& vx, std::vector<double>& vy) {
  e.advance_to(t);  // to the first step at or after t (DEM), to t exactly (event-driven)
  { ce.time() } -> std::same_as<double>;
  { ce.particles() } -> std::convertible_to<const Particles&>;
  ce.synchronized_velocities(vx, vy);  // velocities at time()
  { ce.ledger() } -> std::convertible_to<const Ledger&>;
  { ce.settings().box } -> std::convertible_to<const Box&>;
  ce.state();  // everything a checkpoint needs to continue bit for bit
};

template <class E>
concept TimeSteppedEngine = RunnableEngine<E> && requires(const E& e) {
  { e.steps() } -> std::convertible_to<std::uint64_t>;
  { e.settings().dt } -> std::convertible_to<double>;
  { e.phase_times() } -> std::convertible_to<const PhaseTimes&>;
};

template <class E>
concept EventDrivenEngine = RunnableEngine<E> && !TimeSteppedEngine<E> && requires(const E& e) {
  { e.events() } -> std::convertible_to<std::uint64_t>;
  { e.collisions_made_elastic() } -> std::convertible_to<std::uint64_t>;
  { e.memory_bytes() } -> std::convertible_to<std::size_t>;
};

}  // namespace shaker
