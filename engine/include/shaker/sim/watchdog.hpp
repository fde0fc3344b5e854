#pragma once
// The watchdog: a run whose numbers have gone wrong stops with the step, the disks and the
// values, instead of running on to a summary of NaN. The time-stepped engine checks at
// every step what it already has at hand (the largest speed from the drift, the closest
// pair from the force loop: no extra pass over the disks); the run loop checks at every
// sample what both engines share (finite state, bounded energy, events per time unit).
#include <cmath>
#include <cstdint>
#include <sstream>
#include <stdexcept>
#include <string>

#include "shaker/state/particles.hpp"

namespace shaker {

struct WatchdogError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// Where the run was when a check failed, for the message: `count` steps or events.
inline std::string watchdog_where(std::uint64_t count, double time, const char* unit = "step") {
  std::ostringstream m;
  m << "watchdog: " << unit << " " << count << " (t = " << time << "): ";
  return m.str();
}

// The first disk with a non-finite position or velocity (any in `vx`, `vy` when given).
template <class Velocities>
[[noreturn]] void throw_non_finite(const Particles& p, const Velocities& vx, const Velocities& vy,
                                   const std::string& where) {
  for (std::size_t i = 0; i < p.size(); ++i)
    if (!std::isfinite(p.x[i]) || !std::isfinite(p.y[i]) || !std::isfinite(vx[i]) || !std::isfinite(vy[i])) {
      std::ostringstream m;
      m << where << "disk " << p.id[i] << " has a non-finite state: x " << p.x[i] << " y " << p.y[i] << " vx "
        << vx[i] << " vy " << vy[i];
      throw WatchdogError(m.str());
    }
  throw WatchdogError(where + "a non-finite value");
}

// Checks at each sample of a run: every disk's state finite; the mean kinetic energy per
// disk about the gas's mean flow below `energy_factor` times the largest temperature the
// run was given (the gas is heated only by a wall at T_wall, so a mean far above it is a
// numerical runaway; a flow along the periodic x that a body force drives is no heat,
// and no error of a momentum-conserving scheme makes one: the step's own check bounds how
// far a disk may move); for the
// event-driven engine, events per disk per time unit below `events_per_disk_limit` (an
// inelastic collapse the TC model did not cut).
class Watchdog {
 public:
  static constexpr double energy_factor = 100;
  static constexpr double events_per_disk_limit = 1e6;

  explicit Watchdog(double temperature_scale) : temperature_scale_(temperature_scale) {}

  template <class Velocities>
  void check_state(const Particles& p, const Velocities& vx, const Velocities& vy, const std::string& where) const {
    double energy = 0, flow_x = 0, flow_y = 0;
    for (std::size_t i = 0; i < p.size(); ++i)
      energy += 0.5 * (vx[i] * vx[i] + vy[i] * vy[i]), flow_x += vx[i], flow_y += vy[i];
    bool finite = std::isfinite(energy);
    for (std::size_t i = 0; finite && i < p.size(); ++i) finite = std::isfinite(p.x[i]) && std::isfinite(p.y[i]);
    if (!finite) throw_non_finite(p, vx, vy, where);
    const double n = double(p.size());
    const double per_disk = p.size() ? std::max(0.0, energy / n - 0.5 * (flow_x * flow_x + flow_y * flow_y) / (n * n)) : 0;
    if (per_disk > energy_factor * temperature_scale_) {
      std::size_t fastest = 0;
      for (std::size_t i = 0; i < p.size(); ++i)
        if (vx[i] * vx[i] + vy[i] * vy[i] > vx[fastest] * vx[fastest] + vy[fastest] * vy[fastest]) fastest = i;
      std::ostringstream m;
      m << where << "runaway energy: " << per_disk << " per disk about the mean flow, above " << energy_factor
        << " x the temperature " << temperature_scale_ << "; fastest disk " << p.id[fastest] << " at speed "
        << std::hypot(vx[fastest], vy[fastest]);
      throw WatchdogError(m.str());
    }
  }

  // Events since the previous call, over the simulated time since then.
  void check_event_rate(std::uint64_t events, double time, std::size_t disks) {
    if (last_time_ >= 0 && time > last_time_ && disks > 0) {
      const double rate = double(events - last_events_) / (time - last_time_) / double(disks);
      if (rate > events_per_disk_limit) {
        std::ostringstream m;
        m << watchdog_where(events, time, "event") << rate << " events per disk per time unit since t = "
          << last_time_ << ", above " << events_per_disk_limit
          << ": an inelastic collapse the TC model did not cut (raise --tc-model-time)";
        throw WatchdogError(m.str());
      }
    }
    last_events_ = events;
    last_time_ = time;
  }

 private:
  double temperature_scale_;
  std::uint64_t last_events_ = 0;
  double last_time_ = -1;
};

}  // namespace shaker
