#pragma once
// Private to core/stereo/matchers: post-processing shared by gf and sb --
// the left-right consistency check and the filling of the pixels it rejects.
#include <opencv2/core.hpp>

namespace orchard::stereo::detail {

// Invalidates (NaN) the pixels of a left-reference map `left` whose match in
// the right-reference map `right` (x - d, y) has no disparity or one that
// differs by more than `tolerance`. Returns the mask (255) of the rejected
// pixels that had a disparity.
cv::Mat leftRightCheck(cv::Mat& left, const cv::Mat& right, float tolerance);

// Gives each hole (NaN) inside `mask` the smaller of the nearest disparities
// to its left and right on its row: occlusions hide background, and the
// background is the farther (smaller-disparity) side.
void fillFromBackground(cv::Mat& disparity, const cv::Mat& mask, const cv::Rect& box);

// Hosni et al.'s filling: background fill, then the filled pixels (`holes`,
// non-zero) take the weighted median of the disparities around them, which
// removes the horizontal streaks of the scanline fill. Weights (guide =
// the reference image, CV_8UC3):
//  * bilateral (Hosni et al.'s): exp(-|p - q|^2 / sigmaSpace^2 -
//    |I_p - I_q|^2 / sigmaColour^2), colour in 8-bit levels; computed at the
//    holes only, over disparities rounded to whole pixels;
//  * ximgproc: cv::ximgproc::weightedMedianFilter(WMF_EXP, sigmaColour) on
//    the holes' neighbourhoods -- colour only, over a box.
enum class MedianWeights { kBilateral, kXimgproc };
void weightedMedianFill(cv::Mat& disparity, const cv::Mat& holes, const cv::Mat& mask,
                        const cv::Mat& guide, const cv::Rect& box, int radius, double sigmaColour,
                        double sigmaSpace, MedianWeights weights);

}  // namespace orchard::stereo::detail
