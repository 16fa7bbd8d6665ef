#pragma once
// Private to core/stereo/matchers: aggregation with per-pixel support
// weights (Yoon & Kweon's adaptive support weights; segment-based support),
// for bl, bl-nospatial and sb:
//
//   E(p, d) = sum_q w_r(p, q) w_t(p - d, q - d) e(q, d) / sum_q w_r(p, q) w_t(p - d, q - d)
//
// over the square window of q around p, with the truncated absolute
// difference e(q, d) = min(sum over B, G, R of |I(q) - I'(q - d)|, T) in
// 8-bit levels, then WTA. The weights are not separable, so the cost is
// window^2 x disparities per pixel: it is computed only on the mask's pixels
// (row spans of each work box), which is what makes a 35 x 35 window
// affordable on a trunk. Offsets are the outer loop (each weight map is made
// once per offset and row strip, then used for every disparity), strips of
// rows run in parallel (orchard::parallelFor).
#include <opencv2/core.hpp>

#include "stereo/matchers/matcher_internal.h"

namespace orchard::stereo::detail {

class SupportWeights {
 public:
  virtual ~SupportWeights() = default;
  // w(p, p + (dx, dy)) for the reference pixels p of `pixels` (image
  // coordinates) into `out` (CV_32F, pixels.size()); 0 where p + (dx, dy)
  // is outside the image. Any factor common to the offset may be included.
  virtual void reference(int dy, int dx, const cv::Rect& pixels, cv::Mat& out) const = 0;
  // The same for target pixels (x may be < 0: left of the image, where the
  // cost replicates column d, the weights replicate column 0). Only called
  // when usesTarget().
  virtual bool usesTarget() const = 0;
  virtual void target(int dy, int dx, const cv::Rect& pixels, cv::Mat& out) const = 0;
};

struct SupportJob {
  int radius = 17;          // window (2 radius + 1)^2
  float truncation = 40;    // T, in 8-bit levels (sum over B, G, R)
  int stripRows = 8;        // rows of the box per parallel task
};

// WTA disparity of `in` over the mask, NaN elsewhere.
cv::Mat supportWeightMatch(const MatchInput& in, const SupportWeights& weights, const SupportJob& job);

}  // namespace orchard::stereo::detail
