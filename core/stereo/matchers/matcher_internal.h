#pragma once
// Private to core/stereo/matchers: what the matcher files share. Each matcher
// file describes its own parameters and returns its MatcherInfo from one of
// the factories below; the registry only orders them.
#include <functional>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "framework/errors.h"
#include "framework/params.h"
#include "stereo/matchers/stereo_matcher.h"

namespace orchard::stereo::detail {

// One factory per matcher (file in parentheses).
MatcherInfo fixedWindowMatcher();        // fw            (window_matchers.cpp)
MatcherInfo shiftableWindowMatcher();    // sw            (window_matchers.cpp)
MatcherInfo scanlineDpMatcher();         // lo            (scanline_dp_matcher.cpp)
MatcherInfo adaptiveWeightMatcher();     // bl            (adaptive_weight_matcher.cpp)
MatcherInfo adaptiveWeightNoSpatialMatcher();  // bl-nospatial
MatcherInfo guidedFilterMatcher();       // gf            (guided_filter_matcher.cpp)
MatcherInfo segmentSupportMatcher();     // sb            (segment_matcher.cpp)
MatcherInfo centroidMatcher();           // centroid      (centroid_matcher.cpp)
MatcherInfo blockMatcher();              // bm            (opencv_matchers.cpp)
MatcherInfo sgbmMatcher();               // sgbm          (opencv_matchers.cpp)
MatcherInfo sgbm3WayMatcher();           // sgbm-3way     (opencv_matchers.cpp)
MatcherInfo censusBlockMatcher();        // census-bm     (census_matchers.cpp)
MatcherInfo censusSgbmMatcher();         // census-sgbm   (census_matchers.cpp)

// "bl-nospatial" -> "bl_nospatial_": the prefix of a matcher's parameter keys.
std::string keyPrefix(const std::string& id);

// The reference pixels a call computes: the mask (all 255 when the input has
// none) and its bounding box (empty when the mask is empty).
struct Region {
  cv::Mat mask;  // CV_8U, image size
  cv::Rect box;
};
Region outputRegion(const MatchInput& in);

// The disjoint boxes a masked computation runs on, each with its own
// aggregation margin: the bounding boxes of the mask's connected components,
// merged where their areas grown by `margin` overlap or merging costs less
// than keeping them apart. Segmentation masks carry stray 1-2 px components
// far from the trunk; one bounding box over all of them would span the image.
std::vector<cv::Rect> workBoxes(const Region& region, int margin);

// Runs `perBox(box)` (which returns the CV_32F disparity of the box's pixels,
// box-sized) on every work box and assembles the results on the mask; NaN
// elsewhere. Box-sized results: a trunk's mask has a few stray pixels, and
// each of their boxes must not cost a full image.
cv::Mat assembleBoxes(const Region& region, int margin, cv::Size size,
                      const std::function<cv::Mat(const cv::Rect& box)>& perBox);

// `box` grown by `margin` on every side, clipped to an image of `size`.
cv::Rect grow(const cv::Rect& box, int margin, cv::Size size);

// CV_32F image of `size` filled with NaN.
cv::Mat nanImage(cv::Size size);
// NaN wherever `mask` is zero (in place).
void clearOutside(cv::Mat& disparity, const cv::Mat& mask);

// An odd window size read from `key`; ParamError naming the key when even.
int oddWindow(const ParamSet& params, const std::string& key);

// The disparities a matcher may return for `in`, clipped to those that can
// match anywhere in an image `width` wide: [first, last).
struct DisparityRange {
  int first = 0;
  int last = 0;  // exclusive
  int count() const { return last - first; }
};
DisparityRange disparityRange(const MatchInput& in);

}  // namespace orchard::stereo::detail
