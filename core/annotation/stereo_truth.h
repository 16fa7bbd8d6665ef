#pragma once
// The stereo pipeline's ground truth of one frame, as annotated in the GUI:
// a trunk mask per image (255 = trunk) stored as a PNG beside the image and
// referenced from the frame's sidecar, and optionally the trunk's disparity
// in each image (typed, or picked by matching the trunk in the other image).
#include <opencv2/core.hpp>
#include <optional>
#include <string>

namespace orchard {

struct StereoMaskTruth {
  cv::Mat left, right;              // CV_8U, 255 = trunk; empty: not annotated
  std::string leftFile, rightFile;  // the PNGs, relative to the sidecar (empty: by the rule "<sidecar stem>.left.png")
  std::optional<double> leftDisparity, rightDisparity;  // px
  bool empty() const { return left.empty() && right.empty() && !leftDisparity && !rightDisparity; }
  bool operator==(const StereoMaskTruth& o) const;
};

}  // namespace orchard
