// The paper's "centre-of-mass" disparity (§IV-B last paragraph): one constant
// per trunk, d = mean x of the reference mask - mean x of the target mask,
// painted on the whole reference segment. For the left reference that is
// x_left - x_right > 0; the right reference gets its positive value through
// matchRight's mirroring (x' = W - 1 - x turns x_right - x_left into
// x'_right - x'_left, i.e. reference minus target again).
//
// The paper does not say whether d is rounded. It matters at delta = 1 (pair
// i2: 23.09 against a truth of 22), so rounding is a parameter, on by
// default as the spec's reading proposes.
#include <cmath>
#include <opencv2/imgproc.hpp>

#include "stereo/matchers/matcher_internal.h"

namespace orchard::stereo::detail {
namespace {

constexpr const char* kRound = "centroid_round";

// The centroid of the mask's largest 8-connected region: stray pieces (a
// grass tuft above the border row, a far tree) would pull the centroid of the
// whole mask off the trunk, and they differ between the two images.
double meanX(const cv::Mat& mask, const char* which) {
  if (mask.empty())
    throw Error(std::string("stereo matcher 'centroid': needs the ") + which +
                " image's segment mask (the disparity is the shift between the two segments)");
  cv::Mat labels, stats, centroids;
  const int n = cv::connectedComponentsWithStats(mask != 0, labels, stats, centroids, 8, CV_32S);
  int largest = 0;
  for (int i = 1; i < n; ++i)
    if (largest == 0 || stats.at<int>(i, cv::CC_STAT_AREA) > stats.at<int>(largest, cv::CC_STAT_AREA)) largest = i;
  if (largest == 0) throw Error(std::string("stereo matcher 'centroid': the ") + which + " mask is empty");
  const cv::Moments m = cv::moments(labels == largest, true);
  if (m.m00 <= 0)
    throw Error(std::string("stereo matcher 'centroid': the ") + which + " mask is empty");
  return m.m10 / m.m00;
}

cv::Mat matchCentroid(const MatchInput& in, const ParamSet& p) {
  double d = meanX(in.referenceMask, "reference") - meanX(in.targetMask, "target");
  if (p.flag(kRound)) d = std::round(d);
  cv::Mat out = nanImage(in.reference.size());
  out.setTo(d, in.referenceMask != 0);
  return out;
}

}  // namespace

MatcherInfo centroidMatcher() {
  MatcherInfo m;
  m.id = "centroid";
  m.label = "Centroid: one disparity per segment (mask centre-of-mass shift)";
  m.source = "ISCC 2019 §IV-B: x-centroid of the reference segment minus that of the target segment";
  m.inPaper = true;
  m.params = {ParamSpec::boolean(kRound, "Round to whole pixels", true,
                                 "Round the centroid shift to the nearest integer (the paper does not say; "
                                 "it changes every trunk pixel's error at delta = 1 when the shift is x.5 off).")};
  m.leftReference = matchCentroid;
  return m;
}

}  // namespace orchard::stereo::detail
