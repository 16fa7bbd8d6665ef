// Helpers every matcher file shares (see matcher_internal.h).
#include <algorithm>
#include <cmath>
#include <limits>
#include <opencv2/imgproc.hpp>

#include "stereo/matchers/matcher_internal.h"

namespace orchard::stereo::detail {

std::string keyPrefix(const std::string& id) {
  std::string p = id;
  std::replace(p.begin(), p.end(), '-', '_');
  return p + "_";
}

Region outputRegion(const MatchInput& in) {
  Region r;
  const cv::Size size = in.reference.size();
  if (in.referenceMask.empty()) {
    r.mask = cv::Mat(size, CV_8U, cv::Scalar(255));
    r.box = cv::Rect(cv::Point(0, 0), size);
    return r;
  }
  r.mask = in.referenceMask != 0;
  r.box = cv::boundingRect(r.mask);  // empty rectangle when the mask is empty
  return r;
}

std::vector<cv::Rect> workBoxes(const Region& region, int margin) {
  if (region.box.empty()) return {};
  const cv::Mat mask = region.mask(region.box);
  if (cv::countNonZero(mask) == region.box.area()) return {region.box};  // no mask, or a full box
  cv::Mat labels, stats, centroids;
  const int n = cv::connectedComponentsWithStats(mask, labels, stats, centroids, 8, CV_32S);
  // A fragmented mask (noise, a whole-scene segmentation) is best done in one
  // box; pairwise merging below is quadratic in the component count.
  if (n - 1 > 64) return {region.box};
  std::vector<cv::Rect> boxes;
  for (int i = 1; i < n; ++i)
    boxes.emplace_back(region.box.x + stats.at<int>(i, cv::CC_STAT_LEFT), region.box.y + stats.at<int>(i, cv::CC_STAT_TOP),
                       stats.at<int>(i, cv::CC_STAT_WIDTH), stats.at<int>(i, cv::CC_STAT_HEIGHT));
  // Work is proportional to the grown area; every box also has a fixed cost
  // per disparity (function calls, filter set-up), worth about 32 x 32 px.
  const auto grown = [margin](const cv::Rect& r) {
    return cv::Rect(r.x - margin, r.y - margin, r.width + 2 * margin, r.height + 2 * margin);
  };
  const double overhead = 32.0 * 32.0;
  for (bool merged = true; merged;) {
    merged = false;
    for (std::size_t i = 0; i < boxes.size() && !merged; ++i)
      for (std::size_t j = i + 1; j < boxes.size() && !merged; ++j) {
        const cv::Rect a = grown(boxes[i]), b = grown(boxes[j]);
        const double apart = a.area() + b.area() + overhead;
        if ((a & b).area() > 0 || (a | b).area() <= apart) {
          boxes[i] = boxes[i] | boxes[j];
          boxes.erase(boxes.begin() + static_cast<std::ptrdiff_t>(j));
          merged = true;
        }
      }
  }
  return boxes;
}

cv::Mat assembleBoxes(const Region& region, int margin, cv::Size size,
                      const std::function<cv::Mat(const cv::Rect& box)>& perBox) {
  cv::Mat out = nanImage(size);
  for (const cv::Rect& box : workBoxes(region, margin)) {
    const cv::Mat d = perBox(box);
    CV_Assert(d.type() == CV_32F && d.size() == box.size());
    d.copyTo(out(box), region.mask(box));
  }
  return out;
}

cv::Rect grow(const cv::Rect& box, int margin, cv::Size size) {
  const cv::Rect grown(box.x - margin, box.y - margin, box.width + 2 * margin, box.height + 2 * margin);
  return grown & cv::Rect(cv::Point(0, 0), size);
}

cv::Mat nanImage(cv::Size size) {
  return cv::Mat(size, CV_32F, cv::Scalar(std::numeric_limits<float>::quiet_NaN()));
}

void clearOutside(cv::Mat& disparity, const cv::Mat& mask) {
  if (mask.empty()) return;
  disparity.setTo(std::numeric_limits<float>::quiet_NaN(), mask == 0);
}

int oddWindow(const ParamSet& params, const std::string& key) {
  const long long w = params.integer(key);
  if (w % 2 == 0)
    throw ParamError("parameter '" + key + "': " + std::to_string(w) +
                     " is even; a window is centred on its pixel, so its size must be odd");
  return static_cast<int>(w);
}

DisparityRange disparityRange(const MatchInput& in) {
  DisparityRange r;
  r.first = std::max(0, in.minDisparity);
  // A disparity of the image width or more matches nothing.
  r.last = std::max(r.first, std::min(in.minDisparity + in.numDisparities, in.reference.cols));
  return r;
}

}  // namespace orchard::stereo::detail
