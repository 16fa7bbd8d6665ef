#pragma once
// Stereo matchers of the ISCC 2019 comparison (Table III) and the ones a user
// would otherwise pick from OpenCV, behind one description each: id (for
// --matcher and presets), label, where it comes from, its parameters
// (described once, keys prefixed by the id) and the function.
//
// Conventions, for every matcher:
//  * Input: rectified 8-bit BGR images of equal size; disparity d >= 0 means
//    the reference pixel (x, y) shows the same point as the target's (x - d, y)
//    for the left reference (x + d for the right reference).
//  * Output: CV_32F disparity of the reference image, NaN where the matcher
//    gives none (outside the mask, invalidated, out of range).
//  * Matchers implement the left reference; matchRight() flips both images
//    horizontally, swaps them, matches and flips the result back, so every
//    matcher gets the right reference the same way.
//  * With a mask (non-zero = compute here), work is limited to the mask's
//    bounding box plus the aggregation window and the disparity range.
#include <functional>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "framework/params.h"

namespace orchard::stereo {

struct MatchInput {
  cv::Mat reference;      // CV_8UC3, the image whose disparity is computed
  cv::Mat target;         // CV_8UC3, same size
  cv::Mat referenceMask;  // CV_8U, non-zero: compute here; empty: the whole image
  cv::Mat targetMask;     // CV_8U, the target's segment (the centroid matcher needs both)
  int minDisparity = 0;
  int numDisparities = 64;  // disparities searched: [minDisparity, minDisparity + numDisparities)
};

struct MatcherInfo {
  std::string id;      // "fw", "bl-nospatial", "sgbm-3way"
  std::string label;   // "FW: fixed window, SAD"
  std::string source;  // the method's publication or library call
  bool inPaper = false;  // one of Table III's rows
  ParamSpecList params;  // keys "<id with '-' as '_'>_<name>", e.g. "gf_radius"
  // Left reference (see above). `params` holds at least this matcher's keys.
  std::function<cv::Mat(const MatchInput&, const ParamSet& params)> leftReference;
};

// Every matcher, in the order the GUI and `params stereo` list them.
const std::vector<MatcherInfo>& matchers();
// ParamError naming `id` and listing the ids when unknown.
const MatcherInfo& matcherById(const std::string& id);
std::vector<std::string> matcherIds();
// Every matcher's parameters (not the choice of matcher itself).
ParamSpecList allMatcherParamSpecs();
// A ParamSet of every matcher's parameters at their defaults (tests, tools).
ParamSet defaultMatcherParams();

// Disparity of the left image (input.reference = left, target = right).
cv::Mat matchLeft(const MatcherInfo& m, const MatchInput& input, const ParamSet& params);
// Disparity of the right image: `input.reference` is the right image and
// `input.target` the left one; the result is positive (left x = right x + d).
cv::Mat matchRight(const MatcherInfo& m, const MatchInput& input, const ParamSet& params);

// The disparity range that covers [0, maxDisparity] in OpenCV's units
// (a multiple of 16, at least 16): 16 * ceil((max + 16) / 16) as the ISCC
// reading proposes, leaving room above the largest expected value.
int numDisparitiesFor(double maxDisparity);

}  // namespace orchard::stereo
