#pragma once
// Free-flight algebra of the event-driven engine: when does a disk in straight-line motion,
// or on a parabola under uniform gravity, next touch another disk, a wall, or the edge of
// its cell. Pure functions of positions and
// velocities (no engine state), so that they can be tested alone and the bookkeeping in
// ed_engine.cpp never mixes with the geometry (the same split as
// DynamO's dynamics/ and schedulers/, and Rapaport, The Art of Molecular Dynamics
// Simulation, 2nd ed., ch. 14). Lengths in disk diameters: two disks touch at distance 1.
#include <cmath>
#include <limits>

namespace shaker::ed {

// The time of an event that does not happen.
inline constexpr double never = std::numeric_limits<double>::infinity();

// Time until two unit-diameter disks, relative position r = r_i - r_j and relative
// velocity v = v_i - v_j, come into contact: the smaller root of |r + v t| = 1, which
// exists only if they approach (r . v < 0) and do not miss (discriminant > 0). Written as
// c / (-b + sqrt(d)) rather than (-b - sqrt(d)) / v^2: no cancellation for the nearly
// touching pairs that a collision has just separated from a third disk (Poschel &
// Schwager, Computational Granular Dynamics, sec. 3.2). A pair that round-off has left
// touching or overlapping by a hair while it still approaches collides now (time 0), so
// that it can never pass through itself.
inline double contact_time(double rx, double ry, double vx, double vy) {
  const double b = rx * vx + ry * vy;
  if (b >= 0) return never;
  const double v2 = vx * vx + vy * vy;
  const double c = rx * rx + ry * ry - 1;
  const double discriminant = b * b - v2 * c;
  if (discriminant <= 0) return never;
  if (c <= 0) return 0;
  return c / (-b + std::sqrt(discriminant));
}

// Time until a disk whose centre is `distance` from a wall's contact plane, approaching it
// at normal speed `approach` (positive towards the wall), reaches the plane. A centre past
// the plane by round-off arrives now.
inline double wall_arrival_time(double distance, double approach) {
  if (!(approach > 0)) return never;
  return distance > 0 ? distance / approach : 0;
}

// Time until a coordinate moving at speed v leaves the interval [lo, hi]; 0 for one
// already outside it (by round-off) on the side it is moving to.
inline double interval_exit_time(double x, double v, double lo, double hi) {
  if (v > 0) return hi > x ? (hi - x) / v : 0;
  if (v < 0) return x > lo ? (x - lo) / -v : 0;
  return never;
}

// Under gravity every disk has the same acceleration, so the relative motion of a pair
// stays a straight line and contact_time holds as it is (given the relative position and
// velocity at one time). What becomes a quadratic is the flight against a fixed plane: a
// wall's contact plane or a cell's side.

// A coordinate after `dt` of flight at speed v under acceleration a. With a = 0 the same
// bits as x + v dt.
inline double flown(double x, double v, double a, double dt) { return x + v * dt + 0.5 * a * dt * dt; }

// Time until a point at `distance` from a plane, approaching it at `approach` and
// accelerated towards it by `pull` (negative: away from it), reaches the plane: the
// earlier positive root of distance = approach t + pull t^2 / 2. Each branch is written
// without cancellation, as contact_time is: approaching, 2 d / (u + sqrt(u^2 + 2 a d));
// leaving and pulled back, (sqrt(u^2 + 2 a d) - u) / a. A point a hair past the plane
// (round-off) counts as on it: one approaching arrives now, one leaving comes back after
// the whole arc, 2 |u| / a, so that a disk that has just bounced off a wall never meets it
// again at once. One on the plane at rest with the pull into it arrives now: the wall then
// gives it its speed (see the falling engine's wall hit).
inline double accelerated_arrival_time(double distance, double approach, double pull) {
  if (pull == 0) return wall_arrival_time(distance, approach);
  const double d = distance > 0 ? distance : 0;
  const double discriminant = approach * approach + 2 * pull * d;
  if (discriminant < 0) return never;  // turns back before the plane
  const double root = std::sqrt(discriminant);
  if (approach > 0) return 2 * d / (approach + root);
  if (pull > 0) return (root - approach) / pull;
  return never;  // leaving, and pushed away
}

// Leaving a cell: when, and through which side.
struct CellExit {
  double time = never;
  int axis = 0;       // 0: x, 1: y
  int direction = 0;  // +1 or -1 along the axis
};

// First exit from the rectangle [x_lo, x_hi] x [y_lo, y_hi]; `y_exit_allowed` is false on
// a side that is a wall (the wall event comes first). A tie goes to x: a corner is crossed
// as two events at the same time, x first, so the result is a fixed function of the input.
inline CellExit cell_exit(double x, double y, double vx, double vy, double x_lo, double x_hi, double y_lo,
                          double y_hi, bool y_exit_allowed) {
  const double tx = interval_exit_time(x, vx, x_lo, x_hi);
  const double ty = y_exit_allowed ? interval_exit_time(y, vy, y_lo, y_hi) : never;
  if (tx <= ty) return {tx, 0, vx > 0 ? 1 : -1};
  return {ty, 1, vy > 0 ? 1 : -1};
}

// The same under acceleration (ax, ay): the first of the four sides reached, each from
// accelerated_arrival_time (a disk can turn back and leave through the side it was moving
// away from). `y_lo_exit_allowed`, `y_hi_exit_allowed`: false on a side that is a wall.
// Ties as above: x first, then the lower side.
inline CellExit accelerated_cell_exit(double x, double y, double vx, double vy, double ax, double ay, double x_lo,
                                      double x_hi, double y_lo, double y_hi, bool y_lo_exit_allowed,
                                      bool y_hi_exit_allowed) {
  CellExit best;
  auto consider = [&](double time, int axis, int direction) {
    if (time < best.time) best = {time, axis, direction};
  };
  consider(accelerated_arrival_time(x - x_lo, -vx, -ax), 0, -1);
  consider(accelerated_arrival_time(x_hi - x, vx, ax), 0, 1);
  if (y_lo_exit_allowed) consider(accelerated_arrival_time(y - y_lo, -vy, -ay), 1, -1);
  if (y_hi_exit_allowed) consider(accelerated_arrival_time(y_hi - y, vy, ay), 1, 1);
  return best;
}

}  // namespace shaker::ed
