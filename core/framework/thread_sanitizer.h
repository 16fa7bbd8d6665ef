#pragma once
// ORCHARD_UNDER_TSAN is 1 when this file is compiled with ThreadSanitizer
// (gcc's __SANITIZE_THREAD__ or clang's __has_feature), else 0. The few places
// that must differ under TSan say why where they use it.
#if defined(__SANITIZE_THREAD__)
#define ORCHARD_UNDER_TSAN 1
#elif defined(__has_feature)
#if __has_feature(thread_sanitizer)
#define ORCHARD_UNDER_TSAN 1
#endif
#endif
#ifndef ORCHARD_UNDER_TSAN
#define ORCHARD_UNDER_TSAN 0
#endif

#if ORCHARD_UNDER_TSAN
#include <sanitizer/tsan_interface.h>
#endif

namespace orchard {

// An ordering ThreadSanitizer cannot see, told to it: everything a thread did
// before happensBefore(p) happens before everything another thread does after
// a later happensAfter(p). For handoffs through code that is not instrumented
// (Debian's Qt: a posted event's queue is guarded by Qt's own futex-based
// mutex, invisible to TSan). Nothing without TSan. p is any address both sides
// agree on, usually the object handed over.
inline void happensBefore([[maybe_unused]] const void* p) {
#if ORCHARD_UNDER_TSAN
  __tsan_release(const_cast<void*>(p));
#endif
}
inline void happensAfter([[maybe_unused]] const void* p) {
#if ORCHARD_UNDER_TSAN
  __tsan_acquire(const_cast<void*>(p));
#endif
}

}  // namespace orchard
