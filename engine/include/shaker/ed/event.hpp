#pragma once
// One scheduled event of the event-driven engine and the total order the schedule keeps.
//
// Each disk holds one entry, its next event. An entry is not renewed when its partner
// takes part in another event first: it carries the event counters (stamps) of the disks
// it involves as they were when it was predicted, and when it comes due with a partner's
// counter moved on, the disk's next event is predicted again (ed_engine.cpp).
#include <cstdint>
#include <tuple>

namespace shaker::ed {

// What `partner` holds besides a disk index.
enum EventPartner : std::uint32_t {
  bottom_wall = 0xFFFFFFFFu,
  top_wall = 0xFFFFFFFEu,
  cell_exit_x = 0xFFFFFFFDu,
  cell_exit_y = 0xFFFFFFFCu,
  first_special_partner = cell_exit_y,  // disk indices are below this
};

struct Event {
  double time = 0;
  std::uint32_t i = 0;        // the disk whose prediction this is
  std::uint32_t partner = 0;  // the other disk, or an EventPartner
  // Counters of the velocity changes (collisions, wall hits) of i and of the partner disk
  // when predicted. 32 bits: a stale entry could pass for current only if its partner had
  // a multiple of 2^32 collisions, some 4e9, while i had none, which no gas allows.
  std::uint32_t stamp_i = 0, stamp_partner = 0;

  bool is_pair() const { return partner < first_special_partner; }
};

// Earlier first; ties by a fixed key (disk, partner, stamps), so that the processing order,
// and with it the trajectory, is a function of the initial state only. Total: two events
// that compare equal are equal in every field.
inline bool earlier(const Event& a, const Event& b) {
  return std::tie(a.time, a.i, a.partner, a.stamp_i, a.stamp_partner) <
         std::tie(b.time, b.i, b.partner, b.stamp_i, b.stamp_partner);
}

}  // namespace shaker::ed
