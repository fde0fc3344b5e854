// The event-driven engine's construction from disks or from a saved state, the state it
// saves, its check of an initial state and its memory: everything but the events
// (ed_engine.cpp).
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "ed_engine_detail.hpp"
#include "shaker/ed/ed_engine.hpp"
#include "shaker/ed/free_flight.hpp"

namespace shaker {

using namespace ed_engine_detail;

template <ed::EventSchedule Schedule, BodyForceField BodyForce>
BasicEdEngine<Schedule, BodyForce>::BasicEdEngine(const EdSettings& settings, Particles initial)
    : s_(validated(settings)),
      walls_(walls_of(s_)),
      grid_(settings.box, settings.cell_side),
      view_(std::move(initial)) {
  refuse_gravity_unless<falls>(s_);
  const std::size_t n = view_.x.size();
  if (view_.y.size() != n || view_.vx.size() != n || view_.vy.size() != n || view_.id.size() != n)
    throw std::invalid_argument("initial particle arrays have different lengths");
  if (n >= ed::first_special_partner)
    throw std::invalid_argument("too many disks for 32-bit event partners: " + std::to_string(n));
  const Box& box = s_.box;
  flight_.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    double x = view_.x[i], y = view_.y[i];
    const double vx = view_.vx[i], vy = view_.vy[i];
    if (!std::isfinite(x) || !std::isfinite(y) || !std::isfinite(vx) || !std::isfinite(vy))
      throw std::invalid_argument("initial disk " + std::to_string(i) + " has a non-finite position or velocity");
    x = box.wrap_x(x);
    y = box.wrap_y(y);
    if (!box.periodic_y && !(y >= 0.5 - overlap_tolerance && y <= box.ly - 0.5 + overlap_tolerance)) {
      std::ostringstream m;
      m << "initial disk " << i << " at y = " << y << " crosses a wall (centres must lie in [0.5, " << box.ly - 0.5
        << "])";
      throw std::invalid_argument(m.str());
    }
    view_.x[i] = x;
    view_.y[i] = y;
    flight_[i] = {x, y, vx, vy, 0.0, 0, Contact{}};
  }
  view_.fx.assign(n, 0.0);
  view_.fy.assign(n, 0.0);
  last_collision_.assign(n, -never);
  for (auto& hits : wall_hits_) hits.assign(n, 0);
  grid_.assign(view_.x, view_.y);
  check_initial_state();
  schedule_all();
}

template <ed::EventSchedule Schedule, BodyForceField BodyForce>
BasicEdEngine<Schedule, BodyForce>::BasicEdEngine(const EdSettings& settings, EdState saved)
    : s_(validated(settings)),
      walls_(walls_of(s_)),
      grid_(settings.box, settings.cell_side),
      ledger_(saved.ledger),
      counts_(saved.counts),
      stall_mark_(saved.stall_mark),
      events_at_mark_(saved.events_at_mark),
      booked_work_(saved.booked_body_force_work) {
  refuse_gravity_unless<falls>(s_);
  const std::size_t n = saved.x.size();
  for (const std::size_t size : {saved.y.size(), saved.vx.size(), saved.vy.size(), saved.t.size(),
                                 saved.exit_time.size(), saved.id.size(), saved.stamp.size(), saved.cell.size(),
                                 saved.last_collision.size(), saved.bottom_hits.size(), saved.top_hits.size()})
    if (size != n) throw std::invalid_argument("saved event-driven state is inconsistent");
  flight_.resize(n);
  for (std::size_t i = 0; i < n; ++i)
    flight_[i] = {saved.x[i], saved.y[i], saved.vx[i], saved.vy[i], saved.t[i], saved.stamp[i], Contact{}};
  last_collision_ = std::move(saved.last_collision);
  wall_hits_[bottom] = std::move(saved.bottom_hits);
  wall_hits_[top] = std::move(saved.top_hits);
  view_.resize(n);
  view_.id = std::move(saved.id);
  // Membership is what matters, not the order within a cell: pair predictions do not
  // depend on the order they are made in, and the schedule gives the least in its total order.
  grid_.assign(saved.x, saved.y);
  for (std::uint32_t i = 0; i < n; ++i)
    if (grid_.cell_of(i) != saved.cell[i]) grid_.move(i, saved.cell[i]);
  refresh_view();
  if (saved.pair_time.empty()) {
    // A format 1 state (io/checkpoint_formats.hpp): every disk's contacts predicted again, from now.
    for (std::uint32_t i = 0; i < n; ++i) stream(i, ledger_.time);
    schedule_all();
    return;
  }
  if (saved.pair_time.size() != n || saved.pair_partner.size() != n || saved.pair_stamp.size() != n)
    throw std::invalid_argument("saved event-driven state is inconsistent");
  for (std::size_t i = 0; i < n; ++i) flight_[i].contact = {saved.pair_time[i], saved.pair_partner[i], saved.pair_stamp[i]};
  // Each disk's next event: its entry predicted from its current flight.
  schedule_.reset(n);
  for (const Event& e : saved.queue)
    if (e.i < n && e.stamp_i == flight_[e.i].stamp && earlier(e, schedule_.of(e.i))) schedule_.set(e);
}

template <ed::EventSchedule Schedule, BodyForceField BodyForce>
EdState BasicEdEngine<Schedule, BodyForce>::state() const {
  EdState s;
  const std::size_t n = flight_.size();
  for (auto* v : {&s.x, &s.y, &s.vx, &s.vy, &s.t, &s.exit_time}) v->resize(n);
  s.cell.resize(n);
  s.stamp.resize(n);
  s.pair_time.resize(n);
  s.pair_partner.resize(n);
  s.pair_stamp.resize(n);
  for (std::uint32_t i = 0; i < n; ++i) {
    const Flight& f = flight_[i];
    s.x[i] = f.x, s.y[i] = f.y, s.vx[i] = f.vx, s.vy[i] = f.vy, s.t[i] = f.t;
    s.exit_time[i] = f.t + cell_exit_of(i).time;  // as schedule() found it from this flight
    s.stamp[i] = f.stamp;
    s.pair_time[i] = f.contact.time;
    s.pair_partner[i] = f.contact.partner;
    s.pair_stamp[i] = f.contact.partner_stamp;
    s.cell[i] = grid_.cell_of(i);
  }
  s.id = view_.id;
  s.last_collision = last_collision_;
  s.bottom_hits = wall_hits_[bottom];
  s.top_hits = wall_hits_[top];
  s.queue.reserve(n);
  for (std::uint32_t i = 0; i < n; ++i) s.queue.push_back(schedule_.of(i));
  s.ledger = ledger_;
  s.counts = counts_;
  s.stall_mark = stall_mark_;
  s.events_at_mark = events_at_mark_;
  s.booked_body_force_work = booked_work_;
  return s;
}

template <ed::EventSchedule Schedule, BodyForceField BodyForce>
void BasicEdEngine<Schedule, BodyForce>::check_initial_state() const {
  const double closest2 = (1 - overlap_tolerance) * (1 - overlap_tolerance);
  for (std::uint32_t i = 0; i < flight_.size(); ++i)
    grid_.for_each_near(i, [&](std::uint32_t j) {
      if (j <= i) return;
      const auto [dx, dy] = separation(i, j, 0.0);
      if (dx * dx + dy * dy < closest2) {
        std::ostringstream m;
        m << "initial disks " << i << " and " << j << " overlap (distance " << std::sqrt(dx * dx + dy * dy)
          << " < 1)";
        throw std::invalid_argument(m.str());
      }
    });
}


template <ed::EventSchedule Schedule, BodyForceField BodyForce>
std::size_t BasicEdEngine<Schedule, BodyForce>::memory_bytes() const {
  auto bytes = [](const auto& v) { return v.capacity() * sizeof(v[0]); };
  return bytes(flight_) + bytes(last_collision_) + bytes(wall_hits_[bottom]) +
         bytes(wall_hits_[top]) + grid_.memory_bytes() +
         schedule_.memory_bytes() + bytes(view_.x) + bytes(view_.y) + bytes(view_.vx) + bytes(view_.vy) +
         bytes(view_.fx) + bytes(view_.fy) + bytes(view_.id);
}

// The members defined here, for each engine ed_engine.cpp instantiates.
#define SHAKER_ED_ENGINE_STATE_MEMBERS(Schedule, BodyForce)                                        \
  template BasicEdEngine<Schedule, BodyForce>::BasicEdEngine(const EdSettings&, Particles);      \
  template BasicEdEngine<Schedule, BodyForce>::BasicEdEngine(const EdSettings&, EdState);        \
  template EdState BasicEdEngine<Schedule, BodyForce>::state() const;                            \
  template void BasicEdEngine<Schedule, BodyForce>::check_initial_state() const;                 \
  template std::size_t BasicEdEngine<Schedule, BodyForce>::memory_bytes() const;
SHAKER_ED_ENGINE_STATE_MEMBERS(ed::CalendarEventSchedule, NoBodyForce)
SHAKER_ED_ENGINE_STATE_MEMBERS(ed::ReferenceEventSchedule, NoBodyForce)
SHAKER_ED_ENGINE_STATE_MEMBERS(ed::IndexedHeapEventSchedule, NoBodyForce)
SHAKER_ED_ENGINE_STATE_MEMBERS(ed::CalendarEventSchedule, UniformGravity)
#undef SHAKER_ED_ENGINE_STATE_MEMBERS

}  // namespace shaker
