// The worker-thread setting and its split: every part runs once, a part's
// exception reaches the caller with its own type, and the setting bounds the
// parts.
#include <gtest/gtest.h>

#include <atomic>
#include <vector>

#include "framework/errors.h"
#include "framework/worker_threads.h"

using namespace orchard;

TEST(WorkerThreads, SettingBoundsThePartsAndZeroMeansEveryCore) {
  const ScopedWorkerThreads restore(workerThreads());
  setWorkerThreads(3);
  EXPECT_EQ(workerThreads(), 3);
  EXPECT_EQ(partsFor(1000000, 1000), 3);
  EXPECT_EQ(partsFor(2500, 1000), 2) << "no part smaller than minPerPart";
  EXPECT_EQ(partsFor(10, 1000), 1);
  setWorkerThreads(0);
  EXPECT_EQ(workerThreads(), coreCount());
  setWorkerThreads(1);
  EXPECT_EQ(partsFor(1000000, 1), 1);
}

TEST(WorkerThreads, EveryPartRunsOnceAndTheRangesTileTheWhole) {
  const ScopedWorkerThreads threads(4);
  constexpr std::size_t n = 1003;
  std::vector<std::atomic<int>> hits(n);
  forEachPart(4, [&](int part) {
    const PartRange r = partRange(n, part, 4);
    for (std::size_t i = r.begin; i < r.end; ++i) ++hits[i];
  });
  for (std::size_t i = 0; i < n; ++i) ASSERT_EQ(hits[i].load(), 1) << i;
}

TEST(WorkerThreads, APartsErrorReachesTheCallerAsItself) {
  const ScopedWorkerThreads threads(3);
  std::atomic<int> ran{0};
  try {
    forEachPart(3, [&](int part) {
      ++ran;
      if (part == 1) throw Error("part 1 failed");
    });
    FAIL() << "no exception";
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(), "part 1 failed");
  }
  EXPECT_EQ(ran.load(), 3) << "the other parts still ran to their end";
}
