#include "framework/worker_threads.h"

#include <algorithm>
#include <atomic>
#include <exception>
#include <thread>
#include <vector>

#include "framework/parallel_for.h"

namespace orchard {
namespace {
std::atomic<int>& setting() {
  static std::atomic<int> threads{coreCount()};
  return threads;
}
}  // namespace

int coreCount() { return std::max(1, static_cast<int>(std::thread::hardware_concurrency())); }

int workerThreads() { return setting().load(std::memory_order_relaxed); }

void setWorkerThreads(int n) { setting().store(n <= 0 ? coreCount() : n, std::memory_order_relaxed); }

int partsFor(std::size_t n, std::size_t minPerPart) {
  const std::size_t byWork = n / std::max<std::size_t>(1, minPerPart);
  return static_cast<int>(std::clamp<std::size_t>(byWork, 1, static_cast<std::size_t>(workerThreads())));
}

void forEachPart(int parts, const std::function<void(int part)>& body) {
  if (parts <= 1) {
    body(0);
    return;
  }
  // One stripe per part: OpenCV's pool (std::threads under TSan) runs them.
  // A part's exception (a cancelled run, a bad input) is caught in its
  // thread and the first part's rethrown here: OpenCV would turn it into a
  // cv::Exception with its message only, and a std::thread would terminate.
  std::vector<std::exception_ptr> failed(static_cast<std::size_t>(parts));
  parallelFor(
      cv::Range(0, parts),
      [&](const cv::Range& r) {
        for (int k = r.start; k < r.end; ++k) try {
            body(k);
          } catch (...) {
            failed[static_cast<std::size_t>(k)] = std::current_exception();
          }
      },
      parts);
  for (const std::exception_ptr& e : failed)
    if (e) std::rethrow_exception(e);
}

}  // namespace orchard
