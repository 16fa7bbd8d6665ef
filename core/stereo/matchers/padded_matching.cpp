#include "stereo/matchers/padded_matching.h"

#include <algorithm>
#include <limits>
#include <opencv2/imgproc.hpp>

namespace orchard::stereo::detail {
namespace {

// The crop of `size` around `box`: `left` columns before it (the columns its
// pixels match), `margin` on the other sides, then grown to `minSize` where
// the image allows.
cv::Rect cropAround(const cv::Rect& box, int left, int margin, int minSize, cv::Size size) {
  cv::Rect want(box.x - left, box.y - margin, box.width + left + margin, box.height + 2 * margin);
  if (want.height < minSize) {
    const int grow = (minSize - want.height + 1) / 2;
    want.y -= grow;
    want.height += 2 * grow;
  }
  if (want.width < minSize) want.width = minSize;
  return want & cv::Rect(cv::Point(0, 0), size);
}

}  // namespace

cv::Mat matchPadded(const MatchInput& in, const PaddedGeometry& g,
                    const std::function<cv::Mat(const cv::Mat& reference, const cv::Mat& target)>& compute) {
  const cv::Size size = in.reference.size();
  const Region region = outputRegion(in);
  const int left = std::max(0, in.minDisparity + in.numDisparities);
  return assembleBoxes(region, g.margin, size, [&](const cv::Rect& box) {
    const cv::Rect crop = cropAround(box, left + g.margin, g.margin, g.minSize, size);
    // Black where the crop falls short: the box must clear the invalid band
    // on the left and have its margin on the other sides.
    const int padLeft = std::max(0, g.band + g.margin - (box.x - crop.x));
    const int padTop = std::max(0, g.margin - (box.y - crop.y));
    const int padRight = std::max(0, g.margin - (crop.br().x - box.br().x));
    const int padBottom = std::max(0, g.margin - (crop.br().y - box.br().y));
    // Keep the padded crop at least minSize on each side.
    const int extraRows = std::max(0, g.minSize - (crop.height + padTop + padBottom));
    const int extraCols = std::max(0, g.minSize - (crop.width + padLeft + padRight));
    cv::Mat ref, tgt;
    cv::copyMakeBorder(in.reference(crop), ref, padTop, padBottom + extraRows, padLeft, padRight + extraCols,
                       cv::BORDER_CONSTANT, cv::Scalar::all(0));
    cv::copyMakeBorder(in.target(crop), tgt, padTop, padBottom + extraRows, padLeft, padRight + extraCols,
                       cv::BORDER_CONSTANT, cv::Scalar::all(0));
    const cv::Mat d = compute(ref, tgt);
    CV_Assert(d.type() == CV_32F && d.size() == ref.size());
    // The box within the padded crop.
    return d(cv::Rect(box.x - crop.x + padLeft, box.y - crop.y + padTop, box.width, box.height)).clone();
  });
}

cv::Mat fromFixedPoint(const cv::Mat& disparity16, int first, int last) {
  CV_Assert(disparity16.type() == CV_16S);
  cv::Mat out;
  disparity16.convertTo(out, CV_32F, 1.0 / 16);
  out.setTo(std::numeric_limits<float>::quiet_NaN(), (disparity16 < first * 16) | (disparity16 >= last * 16));
  return out;
}

int roundUpTo16(int n) { return std::max(16, (n + 15) / 16 * 16); }

}  // namespace orchard::stereo::detail
