#include "framework/parallel_for.h"

#include <algorithm>
#include <thread>
#include <vector>

#include "framework/thread_sanitizer.h"

namespace orchard {

void parallelFor(const cv::Range& range, const std::function<void(const cv::Range&)>& body, double stripes) {
#if ORCHARD_UNDER_TSAN
  const int n = range.end - range.start;
  if (n <= 0) return;
  const int parts = std::clamp(stripes > 0 ? static_cast<int>(stripes) : cv::getNumThreads(), 1, n);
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
