#pragma once
// Private to core/stereo/matchers: the colour guided filter (He, Sun & Tang,
// "Guided image filtering", ECCV 2010 / TPAMI 2013) for filtering many
// slices with one guide, as cost-volume filtering does: He et al.'s
// algorithm (box windows of side 2r + 1, eps added to the guide's
// covariance, borders reflected as cv::boxFilter does; a test checks it
// against a direct implementation), with the guide's statistics computed
// once per guide and two 4-channel box means per slice on reused buffers.
//
// Why not cv::ximgproc::guidedFilter: with a 3-channel guide, OpenCV 4.6's
// differs from He et al.'s formula by up to 0.14 on a [0, 1] signal (grey
// guides agree; cf. opencv_contrib issue #760), and it allocates ~20 images
// per call, which dominated the time of a trunk's volume. On Middlebury
// cones the exact filter gives GF 4.1 % bad pixels instead of 5.8 % (no
// post-processing).
#include <opencv2/core.hpp>

namespace orchard::stereo::detail {

// Its buffers are per-thread scratch (fast_filters.h): one filter at a time
// per thread.
class ColourGuidedFilter {
 public:
  // guide: CV_32FC3 (intensities in [0, 1] for the usual eps). `out`: the
  // part of the guide's area where results are wanted (default: all).
  ColourGuidedFilter(const cv::Mat& guide, int radius, double eps, cv::Rect out = cv::Rect());
  // p: CV_32F of the guide's size; q receives the filtered slice on `out`.
  // Each stage is computed only where the next needs it: the window means
  // within r of `out`, the final means on `out` -- for those pixels, exactly
  // the result of filtering the whole guide.
  void filter(const cv::Mat& p, cv::Mat& q);

 private:
  cv::Mat guide_;     // CV_32FC4: [1, B, G, R]
  cv::Mat meanI_;     // CV_32FC4 on mid_: [0, mean B, mean G, mean R]
  // (cov(I) + eps U)^-1 on mid_, its 6 distinct entries as two CV_32FC4:
  // [i00, i01, i02, i11] and [i12, i22, 0, 0].
  cv::Mat inverseA_, inverseB_;
  int radius_;
  cv::Rect out_, mid_;  // in guide coordinates; mid_ = out_ grown by r
  cv::Mat means_, coefficients_, meanCoefficients_;  // CV_32FC4
};

}  // namespace orchard::stereo::detail
