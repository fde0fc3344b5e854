#pragma once
// The future event list. The engine takes the queue as a template parameter (the
// `EventQueue` concept): a binary heap for runs, and a slow, obviously correct linear-scan
// queue that the tests use as an oracle for the heap (DynamO's
// schedulers/sorters/referenceFEL.hpp plays the same role). Both pop the least event in
// the total order of `earlier`, so they give bitwise the same trajectory.
#include <algorithm>
#include <concepts>
#include <cstddef>
#include <vector>

#include "shaker/ed/event.hpp"

namespace shaker::ed {

template <class Q>
concept EventQueue = requires(Q q, const Q cq, const Event& e, bool (*stale)(const Event&)) {
  q.push(e);
  { cq.top() } -> std::convertible_to<Event>;
  q.pop();
  { cq.empty() } -> std::convertible_to<bool>;
  { cq.size() } -> std::convertible_to<std::size_t>;
  { cq.memory_bytes() } -> std::convertible_to<std::size_t>;
  q.clear();
  q.remove_if(stale);  // drops the events for which stale(e) is true
};

// Binary min-heap on a vector: O(log n) push and pop.
class EventHeap {
 public:
  void push(const Event& e) {
    heap_.push_back(e);
    std::push_heap(heap_.begin(), heap_.end(), later);
  }
  const Event& top() const { return heap_.front(); }
  void pop() {
    std::pop_heap(heap_.begin(), heap_.end(), later);
    heap_.pop_back();
  }
  bool empty() const { return heap_.empty(); }
  std::size_t size() const { return heap_.size(); }
  std::size_t memory_bytes() const { return heap_.capacity() * sizeof(Event); }
  void clear() { heap_.clear(); }
  template <class Stale>
  void remove_if(Stale stale) {
    std::erase_if(heap_, stale);
    std::make_heap(heap_.begin(), heap_.end(), later);
  }
  // For checkpoints: the entries in no particular order, and a queue holding them. Pops
  // follow the total order `earlier`, so a restored queue pops what the saved one would.
  std::vector<Event> entries() const { return heap_; }
  void assign(std::vector<Event> entries) {
    heap_ = std::move(entries);
    std::make_heap(heap_.begin(), heap_.end(), later);
  }

 private:
  static bool later(const Event& a, const Event& b) { return earlier(b, a); }
  std::vector<Event> heap_;
};

// Unordered vector, linear search for the least event: O(n) per pop. For tests only.
class ReferenceEventQueue {
 public:
  void push(const Event& e) { events_.push_back(e); }
  const Event& top() const { return *std::min_element(events_.begin(), events_.end(), earlier); }
  void pop() {
    const auto least = std::min_element(events_.begin(), events_.end(), earlier);
    *least = events_.back();
    events_.pop_back();
  }
  bool empty() const { return events_.empty(); }
  std::size_t size() const { return events_.size(); }
  std::size_t memory_bytes() const { return events_.capacity() * sizeof(Event); }
  void clear() { events_.clear(); }
  template <class Stale>
  void remove_if(Stale stale) {
    std::erase_if(events_, stale);
  }
  std::vector<Event> entries() const { return events_; }
  void assign(std::vector<Event> entries) { events_ = std::move(entries); }

 private:
  std::vector<Event> events_;
};

static_assert(EventQueue<EventHeap> && EventQueue<ReferenceEventQueue>);

}  // namespace shaker::ed
