#pragma once
// ORCHARD_AVX2_CLONES before a hot function: an AVX2 and a baseline version,
// the one the CPU runs chosen when the program loads (target_clones, an ifunc).
//
// Not under ThreadSanitizer: the ifunc's resolver runs while the dynamic
// loader relocates the program, before TSan's runtime is set up, and clang
// instruments the resolver too -- the widget tests crashed in
// __tsan_func_entry before main. The baseline version alone is then built.
#include "framework/thread_sanitizer.h"

#if ORCHARD_UNDER_TSAN
#define ORCHARD_AVX2_CLONES
#else
#define ORCHARD_AVX2_CLONES __attribute__((target_clones("avx2", "default")))
#endif
