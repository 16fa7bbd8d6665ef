// The programs' memory policy (framework/memory_policy.h): a buffer freed
// and allocated again, as on every re-run of a pipeline, must not fault its
// pages in again.
#include <gtest/gtest.h>

#include <cstdlib>
#include <cstring>
#include <sys/resource.h>

#include "framework/memory_policy.h"

// Under AddressSanitizer malloc is the sanitizer's, which mallopt does not set.
#if defined(__SANITIZE_ADDRESS__)
#define ORCHARD_OWN_MALLOC 0
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define ORCHARD_OWN_MALLOC 0
#endif
#endif
#ifndef ORCHARD_OWN_MALLOC
#define ORCHARD_OWN_MALLOC 1
#endif

namespace orchard {
namespace {

long minorFaults() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_minflt;
}

// Allocates, touches and frees 8 MB; the page faults it took.
long faultsOfOneRun() {
  constexpr std::size_t kBytes = 8u << 20;
  const long before = minorFaults();
  char* p = static_cast<char*>(std::malloc(kBytes));
  std::memset(p, 1, kBytes);
  asm volatile("" : : "r"(p) : "memory");  // the writes happen
  std::free(p);
  return minorFaults() - before;
}

TEST(MemoryPolicy, AReallocatedBufferIsNotFaultedInAgain) {
#if defined(__GLIBC__) && ORCHARD_OWN_MALLOC
  keepFreedMemoryForReuse();
  faultsOfOneRun();  // the first run faults its 2,048 pages in
  // glibc's defaults would mmap 8 MB afresh every time (2,048 faults).
  EXPECT_LT(faultsOfOneRun(), 100);
#else
  GTEST_SKIP() << "the policy acts on glibc's own allocator only";
#endif
}

}  // namespace
}  // namespace orchard
