#pragma once
// cv::parallel_for_ for OrchardLab's own loops: body(r) for sub-ranges r that
// partition `range`, about `stripes` of them (<= 0: four per worker thread,
// framework/worker_threads.h), on OpenCV's threads; one stripe (or one worker
// thread) runs in the caller's thread.
//
// Under ThreadSanitizer the same sub-ranges run on std::threads, joined before
// the call returns. Debian's OpenCV hands its bodies to TBB, whose scheduler
// orders them through atomics TSan cannot see (TBB is not instrumented), so
// every handoff was reported as a race; with threads TSan sees, what it
// reports is what the bodies themselves share.
#include <functional>
#include <opencv2/core.hpp>

namespace orchard {

void parallelFor(const cv::Range& range, const std::function<void(const cv::Range&)>& body, double stripes = -1);

}  // namespace orchard
