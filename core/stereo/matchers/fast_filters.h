#pragma once
// Private to core/stereo/matchers: what the per-disparity loops of the local
// matchers run 50-130 times per call, made cheap for the small areas of a
// trunk mask.
//  * Scratch buffers that outlive a call, one set per thread: the matchers
//    see the same sizes call after call (a slider, a batch), and faulting in
//    fresh pages on every call cost a third of a trunk match on this VM.
//  * Box mean and min filters with no allocation per call. The box mean
//    matches cv::boxFilter(normalize, BORDER_REFLECT_101) up to float
//    rounding; the min filter matches cv::erode with a square kernel and its
//    default border (pixels outside do not take part).
#include <opencv2/core.hpp>

namespace orchard::stereo::detail {

enum class Scratch {
  kCost, kAggregated, kColumn, kSummed,                       // one slice
  kBandReference, kBandTarget, kDerivedReference, kDerivedTarget,     // the images of a box
  kGuide, kGuideGrid, kGuideMean, kGuideMoments, kGuideMomentMeans, kGuideInverseA, kGuideInverseB,  // per box
  kProducts, kGridInput, kMeans, kCoefficients, kMeanCoefficients, kUpsampled,                // guided filter, per slice
  kCount
};
// A rows x cols header of `type` on this thread's buffer for `slot`; the
// contents are unspecified. Valid until the next call for the same slot on
// the same thread.
cv::Mat scratch(Scratch slot, int rows, int cols, int type);

// out(y, x) = mean of in over the (2r + 1)^2 window around (at.x + x,
// at.y + y), in reflected (101) at its edges. CV_32F, any number of
// channels; `out` is created (or reused) with at's size and must not alias
// `in`. Computing only `at` is what lets a filter chain shrink stage by stage.
void boxMean(const cv::Mat& in, int r, const cv::Rect& at, cv::Mat& out);
void boxMean(const cv::Mat& in, int r, cv::Mat& out);  // at = all of in

// boxMean of the 4-channel image p * g (p CV_32F, g CV_32FC4), without
// forming it: the guided filter's window means of p [1, B, G, R].
void boxMeanOfProducts(const cv::Mat& p, const cv::Mat& g, int r, const cv::Rect& at, cv::Mat& out);

// out(y, x) = min of in over the (2r + 1)^2 window around (at.x + x,
// at.y + y), ignoring the window's part outside `in`. CV_32F, one channel.
void minFilter(const cv::Mat& in, int r, const cv::Rect& at, cv::Mat& out);

}  // namespace orchard::stereo::detail
