#pragma once
// How many threads OrchardLab's heavy stages split their work over: one
// process-wide setting (orchardlab-cli --threads N; the GUI's Parameters >
// Threads). No stage's result depends on it. Every split keeps the outputs
// the same for any thread count: counts and minima are exact whatever the
// order; lists are concatenated in input order; a floating-point sum is
// taken over blocks the data fixes, not the threads, and the blocks' sums
// are added in block order.
#include <cstddef>
#include <functional>

namespace orchard {

int coreCount();       // >= 1
int workerThreads();   // >= 1; default: coreCount()
// n <= 0: one per core. Safe to call while stages run: a split reads the
// setting once, when it starts.
void setWorkerThreads(int n);

// The setting for one scope (a test, a benchmark), restored after.
class ScopedWorkerThreads {
 public:
  explicit ScopedWorkerThreads(int n) : previous_(workerThreads()) { setWorkerThreads(n); }
  ~ScopedWorkerThreads() { setWorkerThreads(previous_); }
  ScopedWorkerThreads(const ScopedWorkerThreads&) = delete;
  ScopedWorkerThreads& operator=(const ScopedWorkerThreads&) = delete;

 private:
  int previous_;
};

// The number of parts `n` items are split into: one per worker thread, but
// no part smaller than `minPerPart` items (a thread's handoff costs some
// microseconds), and at least one.
int partsFor(std::size_t n, std::size_t minPerPart);

// Part `part` of `parts` equal contiguous ranges of [0, n): [begin, end).
struct PartRange {
  std::size_t begin, end;
};
inline PartRange partRange(std::size_t n, int part, int parts) {
  return {n * static_cast<std::size_t>(part) / static_cast<std::size_t>(parts),
          n * static_cast<std::size_t>(part + 1) / static_cast<std::size_t>(parts)};
}

// body(part) for every part in [0, parts), each on its own worker (the
// caller's thread when parts == 1), returning when all have.
void forEachPart(int parts, const std::function<void(int part)>& body);

}  // namespace orchard
