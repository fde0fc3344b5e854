#pragma once
// The exact event-driven (EDMD) engine for smooth inelastic hard disks: the reference the
// soft-disk DEM is checked against (it simulates the paper's hard disks exactly). Serial.
//
// Disks fly straight between events; an event is a disk-disk collision, a wall hit or a
// disk leaving its cell. The standard efficient scheme (Rapaport, The Art of Molecular
// Dynamics Simulation, ch. 14; Poschel & Schwager, Computational Granular Dynamics, ch. 3):
//   - cells no narrower than a diameter, so a disk is paired only with the 3 x 3 block of
//     cells around it, and cell exits are events;
//   - one entry per disk in the schedule, its next event, checked when it comes due
//     against the event counter of its partner; per-disk time stamps: a disk is moved to
//     the current time only when it takes part in an event;
//   - cost per event O(log N) (the schedule) plus the disks of one 3 x 3 block, or of the
//     three cells a cell exit brings into the block.
// Free-flight algebra lives in free_flight.hpp, the collision law in collision_rule.hpp,
// the schedules in event_schedule.hpp; this class only keeps the books.
//
// Inelastic collapse (infinitely many collisions in finite time) is cut by the TC model
// of Luding & McNamara, Granular Matter 1, 113 (1998): a disk-disk collision is elastic if
// either disk collided (with a disk or a wall) less than tc_time before.
//
// Under uniform gravity (FallingEdEngine) every disk flies on a parabola, all with the same
// acceleration: a pair's relative motion stays straight, so contact prediction is
// unchanged, and only the flights against walls and cell sides become quadratics
// (free_flight.hpp). A disk the wall returns too slowly to leave it for more than tc_time
// is given the speed that lifts it for tc_time: the TC model's cut, at the wall (see
// hit_wall in ed_engine.cpp).
//
// Observables go to the same Ledger as the DEM's, with the same meaning (see ledger()).
#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "shaker/ed/cell_grid.hpp"
#include "shaker/effects/body_force.hpp"
#include "shaker/ed/ed_settings.hpp"
#include "shaker/ed/event_schedule.hpp"
#include "shaker/ed/heap_event_schedule.hpp"
#include "shaker/sim/ledger.hpp"
#include "shaker/state/particles.hpp"
#include "shaker/walls/horizontal_wall.hpp"
#include "shaker/walls/wall_rule_registry.hpp"

namespace shaker {

// Counts of what the engine did, beyond the Ledger's collisions and wall hits.
struct EdEventCounts {
  std::uint64_t events = 0;          // processed: collisions + wall hits + cell exits + grazes
  std::uint64_t cell_exits = 0;
  std::uint64_t grazes = 0;          // predicted contacts that round-off turned into a miss
  std::uint64_t made_elastic = 0;    // collisions the TC model made elastic (alpha < 1 only)
  std::uint64_t stale_events = 0;    // entries due with a partner moved on: predicted again
};

// Everything an event-driven run needs to continue bit for bit: each disk's flight since
// its last event (at its own time), event counters, TC and thermal-wall counters, cell,
// its earliest contact predicted and its next event, and the books. `queue`: each disk's
// next event. `pair_*`: each disk's earliest contact (time, partner, the partner's event
// counter then); empty in a state from an older build, which held every pending
// prediction in `queue`: such a run continues from its state with every disk's contacts
// predicted again (the same physics, not the same bits).
struct EdState {
  std::vector<double> x, y, vx, vy, t, exit_time;
  std::vector<std::uint32_t> id, stamp, cell;
  std::vector<double> pair_time;
  std::vector<std::uint32_t> pair_partner, pair_stamp;
  std::vector<double> last_collision;
  std::vector<std::uint64_t> bottom_hits, top_hits;  // per disk: the walls' draw counters
  std::vector<ed::Event> queue;
  Ledger ledger;
  EdEventCounts counts;
  std::uint64_t events_at_mark = 0;
  double stall_mark = 0;
  // The work of gravity up to each disk's own time t (the ledger's adds the flights since).
  double booked_body_force_work = 0;
};

// BodyForce: NoBodyForce (straight flights; settings.gravity must be zero) or
// UniformGravity (parabolic flights under settings.gravity).
template <ed::EventSchedule Schedule, BodyForceField BodyForce = NoBodyForce>
class BasicEdEngine {
 public:
  static constexpr bool falls = has_body_force<BodyForce>;

  // `initial`: non-overlapping disks (shaker::initial_state), x wrapped into [0, lx)
  // (and y into [0, ly) if periodic). Throws std::invalid_argument on bad settings or
  // overlapping / misplaced disks, naming the value.
  BasicEdEngine(const EdSettings& settings, Particles initial);
  // Continues a saved run (same settings).
  BasicEdEngine(const EdSettings& settings, EdState saved);
  EdState state() const;

  // Processes every event up to time t (inclusive), then brings every disk to time t.
  // Splitting a run into more calls does not change the trajectory. Throws
  // std::runtime_error if the run stalls (EdSettings::stall_events) or, with
  // check_overlaps, on an overlap; the engine is then left mid-run.
  void advance_to(double t);

  double time() const { return ledger_.time; }
  // Positions (wrapped into the box) and velocities at time(); fx, fy are zero.
  const Particles& particles() const { return view_; }
  // Velocities at time() (hard disks: the velocities themselves).
  void synchronized_velocities(std::vector<double>& vx, std::vector<double>& vy) const;
  // ledger.time: time(); pairs.contacts_begun: disk-disk collisions; pairs.dissipated_energy:
  // kinetic energy lost in them; pairs.virial_xx_time_integral: sum over collisions of
  // x_ij dP_x,i (the DEM's time integral of sum x_ij F_ij,x, which for impulsive forces is
  // this sum; same for yy); wall hits and the kinetic energy the walls gave. steps and
  // neighbor_builds stay 0.
  const Ledger& ledger() const { return ledger_; }
  std::uint64_t events() const { return counts_.events; }
  std::uint64_t collisions_made_elastic() const { return counts_.made_elastic; }
  const EdEventCounts& event_counts() const { return counts_; }
  const EdSettings& settings() const { return s_; }
  std::size_t memory_bytes() const;

 private:
  // A disk's earliest contact among those it predicted, whatever its cell exits.
  struct Contact {
    double time = ed::never;
    std::uint32_t partner = ed::CellGrid::none;
    std::uint32_t partner_stamp = 0;  // the partner's counter when predicted
  };
  // A disk's motion since its last event: position at its own time t, velocity; the count
  // of the events that changed its velocity; and its earliest predicted contact. One cache
  // line: every event of the disk reads and writes both, and a pair prediction reads the
  // partner's motion. (Its cell exit time, which a saved state holds, is computed when
  // saved: the line has no room for it.)
  struct alignas(64) Flight {
    double x, y, vx, vy, t;
    std::uint32_t stamp;  // collisions and wall hits of this disk
    Contact contact;
  };
  static_assert(sizeof(Flight) == 64);

  void check_initial_state() const;
  void schedule_all();
  void process(const ed::Event& e);
  void collide(std::uint32_t i, std::uint32_t j, double now);
  void hit_wall(std::uint32_t i, WallSide side, double now);
  void exit_cell(std::uint32_t i, int axis, double now);
  void predict_again(std::uint32_t i, std::uint32_t skip_partner, double now);
  void schedule(std::uint32_t i);
  void predict_contacts(std::uint32_t i, std::uint32_t skip_partner);
  void predict_contacts_entering(std::uint32_t i, int axis, int direction);
  void consider_contact(std::uint32_t i, std::uint32_t j);
  bool contact_current(std::uint32_t i) const;
  void stream(std::uint32_t i, double now);
  // Relative position r_i - r_j at time `now`, minimum image.
  Separation separation(std::uint32_t i, std::uint32_t j, double now) const;
  bool is_current(const ed::Event& e) const;
  void guard_progress(double now);
  void check_overlaps_of(std::uint32_t i, double now) const;
  void refresh_view();
  // The earlier of disk i's cell exit and wall hit (straight or falling).
  ed::Event next_exit_or_wall_straight(std::uint32_t i) const;
  ed::Event next_exit_or_wall_falling(std::uint32_t i) const;
  // Disk i's cell exit from its flight and cell (time after the disk's own, and axis).
  ed::CellExit cell_exit_of(std::uint32_t i) const;
  bool straight_y_exit_allowed(std::uint32_t i) const;
  // A flight `dt` after its own time: position and velocity.
  double x_after(const Flight& f, double dt) const {
    if constexpr (falls) return ed::flown(f.x, f.vx, s_.gravity.gx, dt);
    return f.x + f.vx * dt;
  }
  double y_after(const Flight& f, double dt) const {
    if constexpr (falls) return ed::flown(f.y, f.vy, s_.gravity.gy, dt);
    return f.y + f.vy * dt;
  }
  double vx_after(const Flight& f, double dt) const {
    if constexpr (falls) return f.vx + s_.gravity.gx * dt;
    return f.vx;
  }
  double vy_after(const Flight& f, double dt) const {
    if constexpr (falls) return f.vy + s_.gravity.gy * dt;
    return f.vy;
  }

  EdSettings s_;
  std::array<Wall<AnyWallRule>, 2> walls_;  // indexed by WallSide
  std::vector<Flight> flight_;
  std::vector<double> last_collision_;      // for the TC model
  // Per wall and disk: hits so far, the counter of the rule's draws (a pure function of
  // (seed, id, hit number), whatever else happens in the run).
  std::array<std::vector<std::uint64_t>, 2> wall_hits_;
  ed::CellGrid grid_;
  Schedule schedule_;
  Particles view_;
  Ledger ledger_;
  EdEventCounts counts_;
  double stall_mark_ = 0;
  std::uint64_t events_at_mark_ = 0;
  double booked_work_ = 0;  // EdState::booked_body_force_work
};

using EdEngine = BasicEdEngine<ed::CalendarEventSchedule>;
// The same engine on the linear-scan schedule: the tests' oracle for the calendar.
using ReferenceEdEngine = BasicEdEngine<ed::ReferenceEventSchedule>;
// The same engine on the textbook indexed binary heap: the benchmarks' baseline for the calendar.
using HeapEdEngine = BasicEdEngine<ed::IndexedHeapEventSchedule>;
// Under settings.gravity.
using FallingEdEngine = BasicEdEngine<ed::CalendarEventSchedule, UniformGravity>;

extern template class BasicEdEngine<ed::CalendarEventSchedule>;
extern template class BasicEdEngine<ed::ReferenceEventSchedule>;
extern template class BasicEdEngine<ed::IndexedHeapEventSchedule>;
extern template class BasicEdEngine<ed::CalendarEventSchedule, UniformGravity>;

}  // namespace shaker
