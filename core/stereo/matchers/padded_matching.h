#pragma once
// Private to core/stereo/matchers: running OpenCV's matchers (StereoBM,
// StereoSGBM, the census ones) on part of a pair.
//
// Those matchers leave an invalid band on the left of their output, as wide
// as minDisparity + numDisparities (plus half a block), and half a block at
// the other edges (pitfall 11). A trunk near the left border -- or near the
// right one once mirrored for the right reference -- would get nothing. So
// each work box is cropped with the columns its pixels can match, and the
// crop is padded with black where it runs out of image: on the left until
// the box clears the band, elsewhere by the margin. Black is what the
// segmented images I_s have around the trunk anyway.
#include <functional>
#include <opencv2/core.hpp>

#include "stereo/matchers/matcher_internal.h"

namespace orchard::stereo::detail {

struct PaddedGeometry {
  int margin = 0;   // rows/columns of context around the box (half a block at least)
  int band = 0;     // width of the matcher's invalid left band, in columns
  int minSize = 0;  // smallest crop side the matcher accepts (e.g. block + 1)
};

// `compute(reference, target)` gets 8-bit BGR crops of equal size and returns
// their disparity as CV_32F pixels (NaN = none). Results are assembled over
// the work boxes of the mask; NaN elsewhere.
cv::Mat matchPadded(const MatchInput& in, const PaddedGeometry& geometry,
                    const std::function<cv::Mat(const cv::Mat& reference, const cv::Mat& target)>& compute);

// CV_16S disparities x16 (OpenCV's fixed point) -> CV_32F pixels; values
// outside [first, last) -- including the invalid (minDisparity - 1) * 16 --
// become NaN.
cv::Mat fromFixedPoint(const cv::Mat& disparity16, int first, int last);

// OpenCV's BM/SGBM want numDisparities divisible by 16.
int roundUpTo16(int n);

}  // namespace orchard::stereo::detail
