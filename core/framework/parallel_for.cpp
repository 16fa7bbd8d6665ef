#include "framework/parallel_for.h"

#include <algorithm>
#include <thread>
#include <vector>

#include "framework/thread_sanitizer.h"
#include "framework/worker_threads.h"

namespace orchard {

void parallelFor(const cv::Range& range, const std::function<void(const cv::Range&)>& body, double stripes) {
  // The default split follows the worker-thread setting (--threads): four
  // stripes a thread, so that uneven stripes even out; one thread runs the
  // whole range here, without a handoff.
  if (stripes <= 0) stripes = workerThreads() == 1 ? 1 : 4 * workerThreads();
  if (stripes <= 1) {
    if (range.end > range.start) body(range);
    return;
  }
#if ORCHARD_UNDER_TSAN
  const int n = range.end - range.start;
  if (n <= 0) return;
  const int parts = std::clamp(static_cast<int>(stripes), 1, n);
  std::vector<std::thread> threads;
  threads.reserve(static_cast<std::size_t>(parts));
  for (int k = 0; k < parts; ++k)
    threads.emplace_back(body, cv::Range(range.start + n * k / parts, range.start + n * (k + 1) / parts));
  for (std::thread& t : threads) t.join();
#else
  cv::parallel_for_(range, body, stripes);
#endif
}

}  // namespace orchard
