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
