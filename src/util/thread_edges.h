// src/util/thread_edges.h: tell ThreadSanitizer what tbb::parallel_for guarantees.
//
// parallel_for makes everything written before it visible to every body, and everything a body
// writes visible after it returns. Debian's libtbb is not built with TSan, so those edges are
// invisible to it and every captured variable looks racy. Under TSan these calls state exactly
// the two edges (caller -> bodies on one address, bodies -> caller on another) and no more:
// bodies never acquire what other bodies release, so a real race between two tiles is still
// reported. In other builds they compile to nothing. The same four calls state the edges of a
// tbb::task_group task made with defer() (its closure copied on the calling thread before the
// release), run, and waited for.
#pragma once

#if defined(__SANITIZE_THREAD__)
#define QJULIA_TSAN 1
#elif defined(__has_feature)
#if __has_feature(thread_sanitizer)
#define QJULIA_TSAN 1
#endif
#endif

#ifdef QJULIA_TSAN
extern "C" void __tsan_acquire(void* address);
extern "C" void __tsan_release(void* address);
#endif

namespace qjulia::util {

// The sync addresses are process-wide, so that a loop body can reach them without reading its
// own closure (TBB copies the body after any code of ours has run, so those reads would look racy
// too). Concurrent loops then synchronise with each other as well under TSan: that can only hide
// a race, never invent one.
class ParallelForEdges {
  public:
    // On the calling thread, just before parallel_for.
    static void beforeLoop() { release(&start_); }
    // First thing in each body.
    static void bodyStarts() { acquire(&start_); }
    // Last thing in each body.
    static void bodyEnds() { release(&end_); }
    // On the calling thread, right after parallel_for returns.
    static void afterLoop() { acquire(&end_); }

  private:
#ifdef QJULIA_TSAN
    static void acquire(char* a) { __tsan_acquire(a); }
    static void release(char* a) { __tsan_release(a); }
#else
    static void acquire(char*) {}
    static void release(char*) {}
#endif
    static inline char start_ = 0, end_ = 0;
};

}  // namespace qjulia::util
