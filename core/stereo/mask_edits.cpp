#include "stereo/mask_edits.h"

#include <opencv2/imgproc.hpp>

namespace orchard::stereo {

cv::Mat maskOrEmpty(const cv::Mat& mask, cv::Size size) {
  return mask.empty() ? cv::Mat::zeros(size, CV_8U) : mask.clone();
}

cv::Mat paintStroke(const cv::Mat& mask, const std::vector<cv::Point>& points, int radius, bool erase) {
  cv::Mat out = mask.clone();
  const cv::Scalar value = erase ? 0 : 255;
  radius = std::max(radius, 0);
  if (points.size() == 1) cv::circle(out, points.front(), radius, value, cv::FILLED, cv::LINE_8);
  for (std::size_t i = 1; i < points.size(); ++i) {
    // A thick line has round caps of its thickness: the disc of the brush swept along the path.
    cv::line(out, points[i - 1], points[i], value, 2 * radius + 1, cv::LINE_8);
    cv::circle(out, points[i], radius, value, cv::FILLED, cv::LINE_8);
  }
  return out;
}

cv::Mat fillPolygon(const cv::Mat& mask, const std::vector<cv::Point>& points, bool erase) {
  cv::Mat out = mask.clone();
  if (points.size() < 3) return out;
  const std::vector<std::vector<cv::Point>> polys{points};
  cv::fillPoly(out, polys, erase ? 0 : 255, cv::LINE_8);
  return out;
}

cv::Mat fillFromSegmentation(const cv::Mat& mask, const cv::Mat& segmentation, cv::Point seed) {
  cv::Mat out = mask.clone();
  if (segmentation.empty() || !cv::Rect(0, 0, segmentation.cols, segmentation.rows).contains(seed) ||
      !segmentation.at<uchar>(seed))
    return out;
  cv::Mat region = (segmentation > 0) / 255;  // 0/1
  cv::floodFill(region, seed, 2, nullptr, 0, 0, 8);
  out.setTo(255, region == 2);
  return out;
}

}  // namespace orchard::stereo
