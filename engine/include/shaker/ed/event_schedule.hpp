#pragma once
// The future event list: each disk's next event, one entry per disk (Rapaport, The Art of
// Molecular Dynamics Simulation, sec. 14.3; DynamO's per-particle scheduling), ordered by
// `earlier`. The engine takes it as a template parameter (the `EventSchedule` concept): a
// calendar for runs, and a slow, obviously correct linear scan that the tests use as an
// oracle for it (DynamO's schedulers/sorters/referenceFEL.hpp plays the same role). Both
// return the least entry in the total order of `earlier`, so they give bitwise the same
// trajectory.
#include <algorithm>
#include <concepts>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "shaker/ed/event.hpp"
#include "shaker/ed/free_flight.hpp"

namespace shaker::ed {

template <class S>
concept EventSchedule = requires(S s, const S cs, std::size_t n, const Event& e) {
  s.reset(n);  // n disks, none with an event
  s.set(e);    // disk e.i's next event is e, in place of whatever it was
  { s.top() } -> std::convertible_to<Event>;  // the least entry (time `never` when none)
  { cs.of(std::uint32_t{}) } -> std::convertible_to<Event>;
  { cs.size() } -> std::convertible_to<std::size_t>;
  { cs.memory_bytes() } -> std::convertible_to<std::size_t>;
};

// A calendar (Brown, Commun. ACM 31, 1220 (1988); Paul, J. Comput. Phys. 221, 615 (2007)
// for event-driven MD): the entries in buckets of a fixed width of time, a bucket per
// window, the windows wrapping round the buckets; the least entry is the least of the
// first window that holds any, found by a scan of its bucket. O(1) per change when the
// width keeps a few entries in a window: it is measured from the pops every n of them.
class CalendarEventSchedule {
 public:
  void reset(std::size_t n) {
    slots_.assign(n, Slot{});
    for (std::uint32_t i = 0; i < n; ++i) slots_[i].event = Event{.time = never, .i = i};
    std::size_t buckets = 16;
    while (buckets < n) buckets *= 2;
    heads_.assign(buckets, none);
    mask_ = buckets - 1;
    width_ = 0;  // set at the first search, from the entries then
    window_ = 0;
    least_ = none;
    pops_ = 0;
    scanned_ = 0;
    narrowed_ = false;
  }
  void set(const Event& e) {
    const std::uint32_t i = e.i;
    if (window_of(slots_[i].event.time) >= 0) unlink(i);
    slots_[i].event = e;
    if (const std::int64_t w = window_of(e.time); w >= 0) {
      link(i, w);
      if (w < window_) window_ = w;  // keeps every entry at or after the cursor's window
    }
    if (least_ == i)
      least_ = none;
    else if (least_ != none && earlier(e, slots_[least_].event))
      least_ = i;
  }
  const Event& top() {
    if (least_ == none) find_least();
    return slots_[least_].event;
  }
  const Event& of(std::uint32_t i) const { return slots_[i].event; }
  std::size_t size() const { return slots_.size(); }
  std::size_t memory_bytes() const {
    return slots_.capacity() * sizeof(Slot) + heads_.capacity() * sizeof(std::uint32_t);
  }

 private:
  static constexpr std::uint32_t none = 0xFFFFFFFFu;
  static constexpr std::size_t crowded = 64;  // entries in one window
  // A disk's entry and its place in its bucket's list, together in half a cache line: the
  // scan of a bucket reads both. An entry's window is a function of its time (the width
  // changes only when every entry is put in its bucket again), so it is not kept.
  struct alignas(32) Slot {
    Event event;
    std::uint32_t next = none, prev = none;
  };
  static_assert(sizeof(Slot) == 32);
  // The window of an entry at time t; -1 for one kept out of the buckets: never, or before
  // the first search, or so far off (a disk all but at rest) that its window would
  // overflow; the direct search of find_least() finds those. A product rather than a
  // quotient, as it is taken for every entry a search scans: any function of t that does
  // not decrease as t grows keeps the least entry in the first window that holds any.
  std::int64_t window_of(double t) const {
    if (width_ == 0) return -1;
    const double w = t * per_width_;
    return w < 0x1p60 ? static_cast<std::int64_t>(w) : -1;
  }
  std::uint32_t& head(std::int64_t window) { return heads_[static_cast<std::size_t>(window) & mask_]; }
  void link(std::uint32_t i, std::int64_t window) {
    std::uint32_t& h = head(window);
    Slot& slot = slots_[i];
    slot.next = h;
    slot.prev = none;
    if (h != none) slots_[h].prev = i;
    h = i;
  }
  void unlink(std::uint32_t i) {
    Slot& slot = slots_[i];
    if (slot.prev != none)
      slots_[slot.prev].next = slot.next;
    else
      head(window_of(slot.event.time)) = slot.next;
    if (slot.next != none) slots_[slot.next].prev = slot.prev;
    slot.next = slot.prev = none;
  }
  void find_least() {
    // Measured every n pops, and sooner when the windows have come out far too narrow (many
    // empty ones scanned per pop, as after a burst).
    if (width_ == 0 || pops_ >= slots_.size() || scanned_ > 8 * slots_.size() + 64) adapt();
    ++pops_;
    for (std::size_t scanned = 0; scanned <= mask_; ++scanned, ++window_, ++scanned_) {
      std::uint32_t best = none;
      std::size_t in_window = 0;
      double latest = 0;
      for (std::uint32_t j = head(window_); j != none; j = slots_[j].next)
        if (window_of(slots_[j].event.time) == window_) {
          ++in_window;
          latest = std::max(latest, slots_[j].event.time);
          if (best == none || earlier(slots_[j].event, slots_[best].event)) best = j;
        }
      // A burst (a cold cluster's rapid collisions) crowds a window long before the next
      // measurement: narrower windows at once, if that parts them (entries at one time,
      // as in copies of one tile, share a window whatever its width), and once until the
      // next measurement, which costs O(n) then.
      if (in_window > crowded && !narrowed_ && latest - slots_[best].event.time > width_ / 8) {
        narrowed_ = true;
        rebucket(width_ / 8);
        --pops_;
        find_least();
        return;
      }
      if (best != none) {
        least_ = best;
        last_time_ = slots_[best].event.time;
        if (pops_ == 1) mark_time_ = last_time_;
        return;
      }
    }
    // A gap longer than the calendar, or an entry kept out of the buckets: the least
    // directly.
    std::uint32_t best = 0;
    for (std::uint32_t j = 1; j < slots_.size(); ++j)
      if (earlier(slots_[j].event, slots_[best].event)) best = j;
    least_ = best;
    if (const std::int64_t w = window_of(slots_[best].event.time); w >= 0) window_ = w;
    if (slots_[best].event.time < never) last_time_ = slots_[best].event.time;
  }
  // The width that puts about three pops in a window: from the time the pops since the
  // last measurement took, or, at first or after too few of them, from the entries (n
  // disks whose next events come a median time tau after the least pop at about n / tau).
  // The entries are rebucketed when it is off by more than 2.
  void adapt() {
    const std::size_t n = slots_.size();
    double width = width_;
    if (pops_ > 16 && last_time_ > mark_time_) {
      width = 3 * (last_time_ - mark_time_) / (pops_ - 1);
    } else {
      std::vector<double> times;
      for (const Slot& slot : slots_)
        if (slot.event.time < never) times.push_back(slot.event.time);
      if (!times.empty()) {
        const double least = *std::min_element(times.begin(), times.end());
        std::nth_element(times.begin(), times.begin() + times.size() / 2, times.end());
        const double tau = times[times.size() / 2] - least;
        if (tau > 0) width = 3 * tau / n;
      }
      if (!(width > 0)) width = 1;
    }
    if (width_ == 0 || width > 2 * width_ || width < 0.5 * width_) rebucket(width);
    pops_ = 0;
    scanned_ = 0;
    narrowed_ = false;
  }
  void rebucket(double width) {
    width_ = width;
    per_width_ = 1 / width;
    std::fill(heads_.begin(), heads_.end(), none);
    std::int64_t lowest = -1;
    for (std::uint32_t i = 0; i < slots_.size(); ++i) {
      slots_[i].next = slots_[i].prev = none;
      if (const std::int64_t w = window_of(slots_[i].event.time); w >= 0) {
        link(i, w);
        if (lowest < 0 || w < lowest) lowest = w;
      }
    }
    window_ = lowest < 0 ? 0 : lowest;
  }
  std::vector<Slot> slots_;  // per disk
  std::vector<std::uint32_t> heads_;
  std::size_t mask_ = 0;
  double width_ = 0;
  double per_width_ = 0;  // 1 / width_
  std::int64_t window_ = 0;  // no entry is in an earlier window
  std::uint32_t least_ = none;
  std::size_t pops_ = 0;
  std::size_t scanned_ = 0;  // windows, since the last measurement
  bool narrowed_ = false;    // since the last measurement
  double mark_time_ = 0, last_time_ = 0;
};

// Each disk's entry in an array, a linear scan for the least: O(n) per event. Tests only.
class ReferenceEventSchedule {
 public:
  void reset(std::size_t n) {
    entries_.resize(n);
    for (std::uint32_t i = 0; i < n; ++i) entries_[i] = Event{.time = never, .i = i};
  }
  void set(const Event& e) { entries_[e.i] = e; }
  const Event& top() const {
    const Event* least = entries_.data();
    for (const Event& e : entries_)
      if (earlier(e, *least)) least = &e;
    return *least;
  }
  const Event& of(std::uint32_t i) const { return entries_[i]; }
  std::size_t size() const { return entries_.size(); }
  std::size_t memory_bytes() const { return entries_.capacity() * sizeof(Event); }

 private:
  std::vector<Event> entries_;
};

static_assert(EventSchedule<CalendarEventSchedule> && EventSchedule<ReferenceEventSchedule>);

}  // namespace shaker::ed
