#pragma once
// One stereo frame as loaded: the two images (rectified when the calibration
// says they are not), the calibration and the ground truth found beside it.
#include <opencv2/core.hpp>
#include <optional>
#include <string>
#include <vector>

#include "stereo/stereo_calibration.h"
#include "stereo/stereo_files.h"

namespace orchard::stereo {

// Ground truth of a frame. Index 0 = left image, 1 = right image.
struct StereoTruthImages {
  cv::Mat mask[2];       // CV_8U, 255 = trunk
  cv::Mat cutout[2];     // CV_8UC3, the trunk's pixels on black (Table I's reference)
  cv::Mat disparity[2];  // CV_32F px, NaN = none
  cv::Mat nonOccluded;   // CV_8U of the left image, 255 = not occluded (Middlebury, KITTI noc)
  // Dense maps (Middlebury, KITTI, any map valid on most pixels) are scored
  // on the whole image; trunk-only maps (ISCC) by the paper's Table III.
  bool denseDisparity = false;
  bool hasMask() const { return !mask[0].empty() || !mask[1].empty(); }
  bool hasDisparity() const { return !disparity[0].empty() || !disparity[1].empty(); }
  bool any() const { return hasMask() || hasDisparity(); }
};

struct StereoInput {
  std::string name;  // the first image's path
  StereoFiles files;
  cv::Mat leftRaw, rightRaw;  // CV_8UC3 as read (grey images are expanded)
  cv::Mat left, right;        // what is segmented and matched (rectified when needed)
  std::optional<StereoCalibration> calibration;  // of the rectified pair
  bool rectified = false;     // the pair was rectified here
  StereoTruthImages truth;
};

// IoError naming the file: a missing partner, an unreadable image or
// calibration, images of different sizes, truth of the wrong size.
StereoInput loadStereoInput(const std::string& first, const std::string& right = "",
                            const std::string& calibration = "", bool findTruth = true,
                            std::vector<std::string>* filesRead = nullptr);

// Reads a colour or grey image as 8-bit BGR (IoError naming it).
cv::Mat readImageBgr(const std::string& path);

}  // namespace orchard::stereo
