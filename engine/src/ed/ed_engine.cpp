// Event bookkeeping of the event-driven engine: what happens at each kind of event and
// which predictions it renews. The geometry is in free_flight.hpp, the collision law in
// collision_rule.hpp.
//
// One entry per disk in the schedule, its next event: the earliest of its cell exit, its
// wall hit and its earliest predicted contact.
//
// Contacts. When a disk's velocity changes (a collision, a wall hit) it predicts its
// contacts with every disk of its 3 x 3 block and keeps the earliest; when it enters a
// cell it adds the three cells that come into its block, and keeps what it had: its
// flight is the same. A pair that will collide is within one block when it does, so the
// disk that changed last, or last came next to the other, predicted it. A disk does not
// touch its partners' entries: when its own comes due with the partner changed in the
// meantime (the partner's counter moved on), or when it enters a cell with its earliest
// contact out of date, it predicts again over its whole block. Two disks may both hold
// the same collision; the first to come due processes it and the other is then out of
// date.
//
// Predictions are always made from the current time, with every flight carried forward
// to it, so that a root of the contact equation is never a touch in the past.
#include "shaker/ed/ed_engine.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "ed_engine_detail.hpp"
#include "shaker/ed/collision_rule.hpp"
#include "shaker/ed/free_flight.hpp"

namespace shaker {

using namespace ed_engine_detail;

template <ed::EventSchedule Schedule, BodyForceField BodyForce>
void BasicEdEngine<Schedule, BodyForce>::schedule_all() {
  const auto n = static_cast<std::uint32_t>(flight_.size());
  schedule_.reset(n);
  for (std::uint32_t i = 0; i < n; ++i) {
    predict_contacts(i, no_disk);
    schedule(i);
  }
}

template <ed::EventSchedule Schedule, BodyForceField BodyForce>
void BasicEdEngine<Schedule, BodyForce>::advance_to(double t) {
  if (!(t >= time()) || !std::isfinite(t)) {
    std::ostringstream m;
    m << "advance_to(" << t << "): the target time must be finite and not before the engine's time " << time();
    throw std::invalid_argument(m.str());
  }
  while (schedule_.size() > 0 && schedule_.top().time <= t) {
    const Event e = schedule_.top();
    if (!is_current(e)) {
      ++counts_.stale_events;
      predict_again(e.i, no_disk, e.time);
      continue;
    }
    guard_progress(e.time);
    process(e);
  }
  ledger_.time = t;
  refresh_view();
}

template <ed::EventSchedule Schedule, BodyForceField BodyForce>
void BasicEdEngine<Schedule, BodyForce>::synchronized_velocities(std::vector<double>& vx, std::vector<double>& vy) const {
  vx = view_.vx;
  vy = view_.vy;
}

template <ed::EventSchedule Schedule, BodyForceField BodyForce>
bool BasicEdEngine<Schedule, BodyForce>::is_current(const Event& e) const {
  return !e.is_pair() || flight_[e.partner].stamp == e.stamp_partner;
}

// A collapse that the TC model did not cut (tc_time = 0, or too short for the round-off of
// the clock) would repeat events at one time for ever: stop it with a message instead.
template <ed::EventSchedule Schedule, BodyForceField BodyForce>
void BasicEdEngine<Schedule, BodyForce>::guard_progress(double now) {
  if (now > stall_mark_ + stall_resolution * std::max(1.0, std::abs(stall_mark_))) {
    stall_mark_ = now;
    events_at_mark_ = counts_.events;
    return;
  }
  if (counts_.events - events_at_mark_ >= s_.stall_events) {
    std::ostringstream m;
    m << "event-driven run stalled at t = " << now << ": " << counts_.events - events_at_mark_
      << " events without the clock advancing by " << stall_resolution
      << " relative (inelastic collapse; TC time is " << s_.tc_time << ")";
    throw std::runtime_error(m.str());
  }
}

template <ed::EventSchedule Schedule, BodyForceField BodyForce>
void BasicEdEngine<Schedule, BodyForce>::process(const Event& e) {
  ++counts_.events;
  switch (e.partner) {
    case ed::bottom_wall: hit_wall(e.i, WallSide::bottom, e.time); break;
    case ed::top_wall: hit_wall(e.i, WallSide::top, e.time); break;
    case ed::cell_exit_x: exit_cell(e.i, 0, e.time); break;
    case ed::cell_exit_y: exit_cell(e.i, 1, e.time); break;
    default: collide(e.i, e.partner, e.time);
  }
}

template <ed::EventSchedule Schedule, BodyForceField BodyForce>
void BasicEdEngine<Schedule, BodyForce>::collide(std::uint32_t i, std::uint32_t j, double now) {
  Flight& a = flight_[i];
  Flight& b = flight_[j];
  const auto [dx, dy] = separation(i, j, now);
  const double r = std::sqrt(dx * dx + dy * dy);
  const double nx = dx / r, ny = dy / r;
  const double normal_velocity = (vx_after(a, now - a.t) - vx_after(b, now - b.t)) * nx +
                                 (vy_after(a, now - a.t) - vy_after(b, now - b.t)) * ny;
  if (!(normal_velocity < 0)) {
    // Predicted as a touch, separating at contact by round-off: nothing happens, and the
    // other predictions of both disks still hold.
    ++counts_.grazes;
    predict_again(i, j, now);
    return;
  }
  stream(i, now);
  stream(j, now);
  // TC model (Luding & McNamara 1998): still "in contact" with a previous partner.
  const double tc = s_.tc_time;
  const bool in_contact = tc > 0 && (now - last_collision_[i] < tc || now - last_collision_[j] < tc);
  const double restitution = in_contact ? 1.0 : s_.restitution;
  if (in_contact && s_.restitution < 1) ++counts_.made_elastic;
  const ed::CollisionOutcome out = ed::inelastic_collision(nx, ny, normal_velocity, restitution);
  a.vx += out.dvx;
  a.vy += out.dvy;
  b.vx -= out.dvx;
  b.vy -= out.dvy;

  PairTally& pairs = ledger_.pairs;
  ++pairs.contacts_begun;
  pairs.dissipated_energy += out.dissipated;
  // Impulse on i times x_ij: the time integral of x_ij F_ij,x over the collision.
  pairs.virial_xx_time_integral += dx * out.dvx;
  pairs.virial_yy_time_integral += dy * out.dvy;

  last_collision_[i] = last_collision_[j] = now;
  ++flight_[i].stamp;
  ++flight_[j].stamp;
  predict_contacts(i, no_disk);
  predict_contacts(j, i);
  schedule(i);
  schedule(j);
  if (s_.check_overlaps) {
    check_overlaps_of(i, now);
    check_overlaps_of(j, now);
  }
}

template <ed::EventSchedule Schedule, BodyForceField BodyForce>
void BasicEdEngine<Schedule, BodyForce>::hit_wall(std::uint32_t i, WallSide side, double now) {
  stream(i, now);
  Flight& f = flight_[i];
  const std::size_t k = static_cast<std::size_t>(side);
  const Wall<AnyWallRule>& wall = walls_[k];
  const double incoming = -wall.plane.normal * f.vy;
  double outgoing =
      wall.outgoing_speed({.incoming = incoming, .id = view_.id[i], .counter = wall_hits_[k][i], .time = now});
  if constexpr (falls) {
    // Gravity into the wall returns the disk after 2 v / pull: a disk the wall gives (next
    // to) no speed would hit it again and again at one time. As the TC model does for
    // pairs, no contact is shorter than tc_time: the disk leaves with at least the speed
    // that keeps it off the wall that long (it rises pull tc^2 / 8, ~1e-14 diameters at
    // the scenes' gravities). The energy this gives is the wall's, in the ledger.
    const double pull = -wall.plane.normal * s_.gravity.gy;
    if (pull > 0) outgoing = std::max(outgoing, 0.5 * pull * s_.tc_time);
  }
  ++wall_hits_[k][i];
  f.vy = wall.plane.normal * outgoing;
  // On the contact plane exactly: round-off of the flight never accumulates into the wall.
  f.y = wall.plane.contact();
  const double injected = 0.5 * (outgoing * outgoing - incoming * incoming);
  if (side == WallSide::bottom) {
    ++ledger_.bottom_wall_hits;
    ledger_.bottom_wall_injected += injected;
    ledger_.bottom_wall_impulse += outgoing + incoming;
  } else {
    ++ledger_.top_wall_hits;
    ledger_.top_wall_injected += injected;
    ledger_.top_wall_impulse += outgoing + incoming;
  }
  // A wall hit counts as a collision for the TC model: a disk squeezed between a wall and
  // a neighbor must not collapse either.
  last_collision_[i] = now;
  ++f.stamp;
  predict_contacts(i, no_disk);
  schedule(i);
  if (s_.check_overlaps) check_overlaps_of(i, now);
}

template <ed::EventSchedule Schedule, BodyForceField BodyForce>
void BasicEdEngine<Schedule, BodyForce>::exit_cell(std::uint32_t i, int axis, double now) {
  stream(i, now);
  Flight& f = flight_[i];
  int direction = (axis == 0 ? f.vx : f.vy) > 0 ? 1 : -1;
  if constexpr (falls) {
    // At a side it meets at the top of its arc the velocity along the axis is ~0: the side
    // is the one it is at.
    const double at = axis == 0 ? f.x : f.y;
    const int c = axis == 0 ? grid_.column_of(i) : grid_.row_of(i);
    const double lo = axis == 0 ? grid_.x_lo(c) : grid_.y_lo(c), hi = axis == 0 ? grid_.x_hi(c) : grid_.y_hi(c);
    direction = at - lo > hi - at ? 1 : -1;
  }
  // Through the periodic boundary: the coordinate follows the cell.
  if (grid_.step(i, axis, direction)) (axis == 0 ? f.x : f.y) -= direction * (axis == 0 ? s_.box.lx : s_.box.ly);
  ++counts_.cell_exits;
  if (contact_current(i))
    predict_contacts_entering(i, axis, direction);
  else
    predict_contacts(i, no_disk);
  schedule(i);
  if (s_.check_overlaps) check_overlaps_of(i, now);
}

// Disk i's entry came due with its partner changed, or as a graze with skip_partner: its
// contacts predicted again from now.
template <ed::EventSchedule Schedule, BodyForceField BodyForce>
void BasicEdEngine<Schedule, BodyForce>::predict_again(std::uint32_t i, std::uint32_t skip_partner, double now) {
  stream(i, now);
  predict_contacts(i, skip_partner);
  schedule(i);
}

// Disk i's next event, i at its own time: its cell exit, its wall hit if that comes
// first, or its earliest contact. Sets its exit time.
template <ed::EventSchedule Schedule, BodyForceField BodyForce>
void BasicEdEngine<Schedule, BodyForce>::schedule(std::uint32_t i) {
  Event next;
  if constexpr (falls)
    next = next_exit_or_wall_falling(i);
  else
    next = next_exit_or_wall_straight(i);
  const Contact& c = flight_[i].contact;
  const Event contact{c.time, i, c.partner, flight_[i].stamp, c.partner_stamp};
  if (c.partner != no_disk && earlier(contact, next)) next = contact;
  schedule_.set(next);
}

// Disk i's exit from its cell: through any side on a parabola, which can turn back (the y
// sides that are not walls); straight, through the side it flies towards, where that is
// not a wall.
template <ed::EventSchedule Schedule, BodyForceField BodyForce>
ed::CellExit BasicEdEngine<Schedule, BodyForce>::cell_exit_of(std::uint32_t i) const {
  const Flight& f = flight_[i];
  const int cx = grid_.column_of(i), cy = grid_.row_of(i);
  const bool periodic_y = s_.box.periodic_y;
  if constexpr (falls) {
    return ed::accelerated_cell_exit(f.x, f.y, f.vx, f.vy, s_.gravity.gx, s_.gravity.gy, grid_.x_lo(cx),
                                     grid_.x_hi(cx), grid_.y_lo(cy), grid_.y_hi(cy), periodic_y || cy > 0,
                                     periodic_y || cy + 1 < grid_.ny());
  } else {
    return ed::cell_exit(f.x, f.y, f.vx, f.vy, grid_.x_lo(cx), grid_.x_hi(cx), grid_.y_lo(cy), grid_.y_hi(cy),
                         straight_y_exit_allowed(i));
  }
}

// Whether a straight flight leaves its cell through the y side it flies towards: always in
// a box periodic in y, else unless that side is a wall.
template <ed::EventSchedule Schedule, BodyForceField BodyForce>
bool BasicEdEngine<Schedule, BodyForce>::straight_y_exit_allowed(std::uint32_t i) const {
  const int cy = grid_.row_of(i);
  return s_.box.periodic_y || (flight_[i].vy < 0 ? cy > 0 : cy + 1 < grid_.ny());
}

// The flat engine's cell exit or wall hit, whichever comes first.
template <ed::EventSchedule Schedule, BodyForceField BodyForce>
ed::Event BasicEdEngine<Schedule, BodyForce>::next_exit_or_wall_straight(std::uint32_t i) const {
  const Flight& f = flight_[i];
  const ed::CellExit exit = cell_exit_of(i);
  Event next{.time = never, .i = i, .partner = ed::cell_exit_x, .stamp_i = f.stamp};
  if (exit.time < never) next = {f.t + exit.time, i, exit.axis == 0 ? ed::cell_exit_x : ed::cell_exit_y, f.stamp, 0};
  if (!straight_y_exit_allowed(i) && f.vy != 0) {
    // The wall the disk flies towards, from the row of cells at it: from any other row the
    // disk leaves its cell first (a row's side is a diameter or more from the wall, its
    // contact plane half of one). The distance to its contact plane as normal (y - c),
    // which is exact in the sign flip for either normal.
    const std::size_t k = f.vy < 0 ? bottom : top;
    const WallPlane& plane = walls_[k].plane;
    const double arrival = ed::wall_arrival_time(plane.normal * (f.y - plane.contact()), -plane.normal * f.vy);
    const Event wall{f.t + arrival, i, k == bottom ? ed::bottom_wall : ed::top_wall, f.stamp, 0};
    if (arrival < never && earlier(wall, next)) next = wall;
  }
  return next;
}

// The falling engine's cell exit or wall hit, whichever comes first. A parabola can turn
// back, so every side is looked at: the x sides, the y sides that are not walls, and a
// wall from the row of cells at it (from any other row the disk leaves its cell first).
template <ed::EventSchedule Schedule, BodyForceField BodyForce>
ed::Event BasicEdEngine<Schedule, BodyForce>::next_exit_or_wall_falling(std::uint32_t i) const {
  const Flight& f = flight_[i];
  const int cy = grid_.row_of(i);
  const bool periodic_y = s_.box.periodic_y;
  const double gy = s_.gravity.gy;
  const ed::CellExit exit = cell_exit_of(i);
  Event next{.time = never, .i = i, .partner = ed::cell_exit_x, .stamp_i = f.stamp};
  if (exit.time < never) next = {f.t + exit.time, i, exit.axis == 0 ? ed::cell_exit_x : ed::cell_exit_y, f.stamp, 0};
  if (periodic_y) return next;
  for (const std::size_t k : {bottom, top}) {
    if (k == bottom ? cy != 0 : cy + 1 != grid_.ny()) continue;
    const WallPlane& plane = walls_[k].plane;
    const double arrival = ed::accelerated_arrival_time(plane.normal * (f.y - plane.contact()), -plane.normal * f.vy,
                                                        -plane.normal * gy);
    const Event wall{f.t + arrival, i, k == bottom ? ed::bottom_wall : ed::top_wall, f.stamp, 0};
    if (arrival < never && earlier(wall, next)) next = wall;
  }
  return next;
}

// Disk i's earliest contact with the disks of its 3 x 3 block but skip_partner; i at the
// current time.
template <ed::EventSchedule Schedule, BodyForceField BodyForce>
void BasicEdEngine<Schedule, BodyForce>::predict_contacts(std::uint32_t i, std::uint32_t skip_partner) {
  flight_[i].contact = Contact{};
  grid_.for_each_near(i, [&](std::uint32_t j) {
    if (j != i && j != skip_partner) consider_contact(i, j);
  });
}

// Disk i has just stepped into its cell along axis in direction: the disks of the cells
// that come into its block.
template <ed::EventSchedule Schedule, BodyForceField BodyForce>
void BasicEdEngine<Schedule, BodyForce>::predict_contacts_entering(std::uint32_t i, int axis, int direction) {
  grid_.for_each_entering(i, axis, direction, [&](std::uint32_t j) { consider_contact(i, j); });
}

// The contact of i (at the current time) with j, kept if it is i's earliest. Ties go to
// the lower partner, so that the choice does not depend on the order of the cells' lists.
template <ed::EventSchedule Schedule, BodyForceField BodyForce>
void BasicEdEngine<Schedule, BodyForce>::consider_contact(std::uint32_t i, std::uint32_t j) {
  const Flight& a = flight_[i];
  const Flight& b = flight_[j];
  const double now = a.t;
  const double since = now - b.t;
  const auto [dx, dy] = s_.box.separation(a.x - x_after(b, since), a.y - y_after(b, since));
  const double dt = ed::contact_time(dx, dy, a.vx - vx_after(b, since), a.vy - vy_after(b, since));
  if (dt == never) return;
  Contact& best = flight_[i].contact;
  const double t = now + dt;
  if (t < best.time || (t == best.time && j < best.partner)) best = {t, j, b.stamp};
}

// Whether i's earliest contact still stands: none, or its partner unchanged since.
template <ed::EventSchedule Schedule, BodyForceField BodyForce>
bool BasicEdEngine<Schedule, BodyForce>::contact_current(std::uint32_t i) const {
  const Contact& c = flight_[i].contact;
  return c.partner == no_disk || flight_[c.partner].stamp == c.partner_stamp;
}

template <ed::EventSchedule Schedule, BodyForceField BodyForce>
void BasicEdEngine<Schedule, BodyForce>::stream(std::uint32_t i, double now) {
  Flight& f = flight_[i];
  const double dt = now - f.t;
  if constexpr (falls) {
    const double x = x_after(f, dt), y = y_after(f, dt);
    booked_work_ += s_.gravity.gx * (x - f.x) + s_.gravity.gy * (y - f.y);
    f.vx = vx_after(f, dt);
    f.vy = vy_after(f, dt);
    f.x = x;
    f.y = y;
  } else {
    f.x += f.vx * dt;
    f.y += f.vy * dt;
  }
  f.t = now;
}

template <ed::EventSchedule Schedule, BodyForceField BodyForce>
Separation BasicEdEngine<Schedule, BodyForce>::separation(std::uint32_t i, std::uint32_t j, double now) const {
  const Flight& a = flight_[i];
  const Flight& b = flight_[j];
  return s_.box.separation(x_after(a, now - a.t) - x_after(b, now - b.t), y_after(a, now - a.t) - y_after(b, now - b.t));
}

// The checking build's invariant after an event of disk i: no overlap with a neighbor or
// a wall, and i inside its cell, each beyond round-off.
template <ed::EventSchedule Schedule, BodyForceField BodyForce>
void BasicEdEngine<Schedule, BodyForce>::check_overlaps_of(std::uint32_t i, double now) const {
  const double closest2 = (1 - overlap_tolerance) * (1 - overlap_tolerance);
  auto fail = [&](const std::string& what) {
    std::ostringstream m;
    m << "overlap check failed at t = " << now << ", event " << counts_.events << ": " << what;
    throw std::runtime_error(m.str());
  };
  grid_.for_each_near(i, [&](std::uint32_t j) {
    if (j == i) return;
    const auto [dx, dy] = separation(i, j, now);
    if (dx * dx + dy * dy < closest2)
      fail("disks " + std::to_string(i) + " and " + std::to_string(j) + " at distance " +
           std::to_string(std::sqrt(dx * dx + dy * dy)));
  });
  const Flight& f = flight_[i];
  const double y = y_after(f, now - f.t), x = x_after(f, now - f.t);
  if (!s_.box.periodic_y && !(y >= 0.5 - overlap_tolerance && y <= s_.box.ly - 0.5 + overlap_tolerance))
    fail("disk " + std::to_string(i) + " at y = " + std::to_string(y) + " crosses a wall");
  const int cx = grid_.column_of(i), cy = grid_.row_of(i);
  if (!(x >= grid_.x_lo(cx) - overlap_tolerance && x <= grid_.x_hi(cx) + overlap_tolerance &&
        y >= grid_.y_lo(cy) - overlap_tolerance && y <= grid_.y_hi(cy) + overlap_tolerance))
    fail("disk " + std::to_string(i) + " has left its cell");
}

template <ed::EventSchedule Schedule, BodyForceField BodyForce>
void BasicEdEngine<Schedule, BodyForce>::refresh_view() {
  const double t = time();
  const Box& box = s_.box;
  double pending_work = 0;  // of the flights since each disk's own time
  for (std::size_t i = 0; i < flight_.size(); ++i) {
    const Flight& f = flight_[i];
    const double x = x_after(f, t - f.t), y = y_after(f, t - f.t);
    if constexpr (falls) pending_work += s_.gravity.gx * (x - f.x) + s_.gravity.gy * (y - f.y);
    view_.x[i] = box.wrap_x(x);
    view_.y[i] = box.wrap_y(y);
    view_.vx[i] = vx_after(f, t - f.t);
    view_.vy[i] = vy_after(f, t - f.t);
  }
  if constexpr (falls) ledger_.body_force_work = booked_work_ + pending_work;
}

// The members defined here (those of construction and saved states: ed_engine_state.cpp).
template class BasicEdEngine<ed::CalendarEventSchedule>;
template class BasicEdEngine<ed::ReferenceEventSchedule>;
template class BasicEdEngine<ed::IndexedHeapEventSchedule>;
template class BasicEdEngine<ed::CalendarEventSchedule, UniformGravity>;

}  // namespace shaker
