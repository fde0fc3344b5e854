#pragma once
// The future event list: each disk's next event, one entry per disk (Rapaport, The Art of
// Molecular Dynamics Simulation, sec. 14.3; DynamO's per-particle scheduling), ordered by
// `earlier`. The engine takes it as a template parameter (the `EventSchedule` concept): an
// indexed binary heap for runs, and a slow, obviously correct linear scan that the tests
// use as an oracle for the heap (DynamO's schedulers/sorters/referenceFEL.hpp plays the
// same role). Both return the least entry in the total order of `earlier`, so they give
// bitwise the same trajectory.
#include <algorithm>
#include <bit>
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
  { cs.top() } -> std::convertible_to<Event>;  // the least entry (time `never` when none)
  { cs.of(std::uint32_t{}) } -> std::convertible_to<Event>;
  { cs.size() } -> std::convertible_to<std::size_t>;
  { cs.memory_bytes() } -> std::convertible_to<std::size_t>;
};

// The disks in a 4-ary min-heap keyed by their entries' (time, disk), with each disk's
// place in the heap: O(log n) to change one disk's entry. Keys sit in the heap nodes
// themselves, so that a sift walks one array, four children to a cache line, and each key
// is one 128-bit integer: the time's bits (an order-preserving map of the non-negative
// doubles), then the disk. Which child is least is a coin toss that a branch predictor
// cannot learn, so it is chosen by integer compares without branches.
class IndexedEventHeap {
 public:
  void reset(std::size_t n) {
    entries_.assign(n, Event{});
    nodes_.resize(n);
    place_.resize(n);
    for (std::uint32_t i = 0; i < n; ++i) {
      entries_[i] = Event{.time = never, .i = i};
      nodes_[i] = key(never, i);
      place_[i] = i;
    }
  }
  void set(const Event& e) {
    entries_[e.i] = e;
    std::size_t k = place_[e.i];
    const Key node = key(e.time, e.i);
    if (k > 0 && node < nodes_[(k - 1) / arity]) {
      do {
        const std::size_t parent = (k - 1) / arity;
        move_node(k, nodes_[parent]);
        k = parent;
      } while (k > 0 && node < nodes_[(k - 1) / arity]);
    } else {
      const std::size_t n = nodes_.size();
      for (std::size_t first = arity * k + 1; first < n; first = arity * k + 1) {
        std::size_t least = first;
        if (first + arity <= n) {
          const Key* c = &nodes_[first];
          const std::size_t a = c[1] < c[0], b = 2 + (c[3] < c[2]);
          least = first + (c[b] < c[a] ? b : a);
        } else {
          for (std::size_t c = first + 1; c < n; ++c) least = nodes_[c] < nodes_[least] ? c : least;
        }
        if (!(nodes_[least] < node)) break;
        move_node(k, nodes_[least]);
        k = least;
      }
    }
    move_node(k, node);
  }
  const Event& top() const { return entries_[disk(nodes_.front())]; }
  const Event& of(std::uint32_t i) const { return entries_[i]; }
  std::size_t size() const { return nodes_.size(); }
  std::size_t memory_bytes() const {
    return entries_.capacity() * sizeof(Event) + nodes_.capacity() * sizeof(Key) +
           place_.capacity() * sizeof(std::uint32_t);
  }

 private:
  static constexpr std::size_t arity = 4;
  // One entry per disk: (time, disk) orders the entries as `earlier` does. Event times
  // are >= 0 or never (+inf); + 0.0 makes a -0 into +0.
  using Key = unsigned __int128;
  static Key key(double time, std::uint32_t i) {
    return static_cast<Key>(std::bit_cast<std::uint64_t>(time + 0.0)) << 32 | i;
  }
  static std::uint32_t disk(Key k) { return static_cast<std::uint32_t>(k); }
  void move_node(std::size_t k, Key node) {
    nodes_[k] = node;
    place_[disk(node)] = static_cast<std::uint32_t>(k);
  }
  std::vector<Event> entries_;        // per disk
  std::vector<Key> nodes_;            // the heap
  std::vector<std::uint32_t> place_;  // per disk: its node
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

static_assert(EventSchedule<IndexedEventHeap> && EventSchedule<ReferenceEventSchedule>);

}  // namespace shaker::ed
