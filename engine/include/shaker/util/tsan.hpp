#pragma once
// What ThreadSanitizer cannot see of a parallel loop. TBB orders a task after the code
// that started its loop, and the loop's return after its last task, but it does so inside
// libtbb, which is not built with TSan: without help every loop reports races between the
// caller and the blocks, and between the scheduler's own writes and reads of its tasks.
// The loops in parallel.hpp state those two edges, and read what the scheduler handed
// them (the range, the body's captures) outside TSan's view; the blocks' accesses to the
// program's data are then judged against each other, which is the check that matters.
// tools/tsan.supp silences what remains: races whose top frame is inside TBB's headers.
// Everything here compiles to nothing without -fsanitize=thread.
#if defined(__SANITIZE_THREAD__)
#define SHAKER_TSAN 1
#elif defined(__has_feature)
#if __has_feature(thread_sanitizer)
#define SHAKER_TSAN 1
#endif
#endif

#ifdef SHAKER_TSAN
extern "C" {
void __tsan_acquire(void* addr);
void __tsan_release(void* addr);
void AnnotateIgnoreReadsBegin(const char* file, int line);
void AnnotateIgnoreReadsEnd(const char* file, int line);
}
#endif

namespace shaker::tsan {

// The happens-before edges of one parallel loop; lives on the caller's stack.
class LoopEdges {
 public:
  void before_loop() { release(&fork_); }  // caller, before starting the loop
  void block_begins() { acquire(&fork_); }  // task, before its block
  void block_ends() { release(&join_); }    // task, after its block
  void after_loop() { acquire(&join_); }    // caller, once the loop returned

 private:
#ifdef SHAKER_TSAN
  static void acquire(void* a) { __tsan_acquire(a); }
  static void release(void* a) { __tsan_release(a); }
#else
  static void acquire(void*) {}
  static void release(void*) {}
#endif
  char fork_ = 0, join_ = 0;
};

// read() with TSan not looking: for the task's own fields, which the scheduler wrote.
template <class Read>
auto read_task_fields(const Read& read) {
#ifdef SHAKER_TSAN
  AnnotateIgnoreReadsBegin(__FILE__, __LINE__);
  auto value = read();
  AnnotateIgnoreReadsEnd(__FILE__, __LINE__);
  return value;
#else
  return read();
#endif
}

}  // namespace shaker::tsan
