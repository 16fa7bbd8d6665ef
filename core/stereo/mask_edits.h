#pragma once
// Editing a trunk mask (CV_8U, 255 = trunk) by the gestures of the GUI's
// annotation tools. Each returns the edited copy; the caller makes it one
// undoable step.
#include <opencv2/core.hpp>
#include <vector>

namespace orchard::stereo {

// A brush (value 255) or eraser (0) stroke: discs of `radius` px along the
// polyline through `points` (one point: a dot).
cv::Mat paintStroke(const cv::Mat& mask, const std::vector<cv::Point>& points, int radius, bool erase);
// A filled polygon (or its erasure).
cv::Mat fillPolygon(const cv::Mat& mask, const std::vector<cv::Point>& points, bool erase);
// The 8-connected region of `segmentation` under `seed` added to the mask
// (a click on a segmented trunk takes it as truth). Unchanged when the seed
// is outside the segmentation.
cv::Mat fillFromSegmentation(const cv::Mat& mask, const cv::Mat& segmentation, cv::Point seed);
// An empty mask of the image's size when `mask` is empty, else `mask`.
cv::Mat maskOrEmpty(const cv::Mat& mask, cv::Size size);

}  // namespace orchard::stereo
