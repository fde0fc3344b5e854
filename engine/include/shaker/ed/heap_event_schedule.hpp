#pragma once
// The textbook future event list of event-driven MD: a binary heap of the disks' entries,
// each disk's place in it indexed so that a new prediction moves its entry in place,
// O(log n) per change (Rapaport, The Art of Molecular Dynamics Simulation, sec. 14.3, keeps
// a tree to the same end). The benchmarks measure the calendar (event_schedule.hpp)
// against it in the same engine (shaker-bench-ed --schedule). It returns the least entry
// in the total order of `earlier`, as the calendar does, so the trajectory is the same.
#include <cstddef>
#include <cstdint>
#include <numeric>
#include <vector>

#include "shaker/ed/event.hpp"
#include "shaker/ed/event_schedule.hpp"  // the EventSchedule concept
#include "shaker/ed/free_flight.hpp"

namespace shaker::ed {

class IndexedHeapEventSchedule {
 public:
  void reset(std::size_t n) {
    events_.resize(n);
    for (std::uint32_t i = 0; i < n; ++i) events_[i] = Event{.time = never, .i = i};
    // All at `never`, ordered by disk: the identity is a heap.
    heap_.resize(n);
    std::iota(heap_.begin(), heap_.end(), 0u);
    place_ = heap_;
  }
  void set(const Event& e) {
    const bool sooner = earlier(e, events_[e.i]);
    events_[e.i] = e;
    if (sooner)
      rise(place_[e.i]);
    else
      sink(place_[e.i]);
  }
  const Event& top() const { return events_[heap_[0]]; }
  const Event& of(std::uint32_t i) const { return events_[i]; }
  std::size_t size() const { return events_.size(); }
  std::size_t memory_bytes() const {
    return events_.capacity() * sizeof(Event) + (heap_.capacity() + place_.capacity()) * sizeof(std::uint32_t);
  }

 private:
  bool before(std::size_t a, std::size_t b) const { return earlier(events_[heap_[a]], events_[heap_[b]]); }
  void put(std::size_t k, std::uint32_t disk) {
    heap_[k] = disk;
    place_[disk] = static_cast<std::uint32_t>(k);
  }
  void rise(std::size_t k) {
    const std::uint32_t disk = heap_[k];
    while (k > 0) {
      const std::size_t parent = (k - 1) / 2;
      if (!earlier(events_[disk], events_[heap_[parent]])) break;
      put(k, heap_[parent]);
      k = parent;
    }
    put(k, disk);
  }
  void sink(std::size_t k) {
    const std::uint32_t disk = heap_[k];
    const std::size_t n = heap_.size();
    for (;;) {
      std::size_t child = 2 * k + 1;
      if (child >= n) break;
      if (child + 1 < n && before(child + 1, child)) ++child;
      if (!earlier(events_[heap_[child]], events_[disk])) break;
      put(k, heap_[child]);
      k = child;
    }
    put(k, disk);
  }

  std::vector<Event> events_;        // per disk
  std::vector<std::uint32_t> heap_;  // disks, each entry no later than its children's
  std::vector<std::uint32_t> place_;  // per disk: its place in heap_
};

static_assert(EventSchedule<IndexedHeapEventSchedule>);

}  // namespace shaker::ed
