#pragma once
// The ISCC 2019 pipeline over one stereo frame: the segmentation's stages on
// each image (left and right on their own), then disparity on the segments by
// the chosen matcher in both directions, then points where a calibration
// exists. Each stage's output stays in the frame for the GUI's layers.
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "framework/cloud.h"
#include "framework/param_bindings.h"
#include "framework/pipeline.h"
#include "stereo/stereo_input.h"
#include "stereo/trunk_segmentation.h"

namespace orchard::stereo {

// The disparity stage's own parameters (each matcher's are its own, see
// matchers/stereo_matcher.h).
struct DisparityParams {
  int matcher = 0;        // index into matchers()
  int numDisparities = 0; // disparities searched (0 .. n-1); 0: from the segments' centroid shift, or width / 8 with full
  bool full = false;      // match the whole image, not only the segment (Middlebury, KITTI)
  static const ParamBindings<DisparityParams>& bindings();
  static const ParamSpecList& specs();  // with the matcher choice and every matcher's parameters
};

struct StereoFrame {
  std::shared_ptr<const StereoInput> input;
  Segmentation seg[2];   // 0 = left, 1 = right
  cv::Mat disparity[2];  // D_1^(1) (left reference), D_2^(2) (right reference); CV_32F, NaN = none
  std::string matcher;   // id used
  int numDisparities = 0;
  PointCloud cloud;      // the trunk's points (body frame), with a calibration
  StageCache cache;
  void setInput(std::shared_ptr<const StereoInput> in) {
    input = std::move(in);
    cache.inputChanged();
  }
};

// For a chain that needs the scene, not the trunk (stereo-trunks): the left
// image's disparity over the whole image by the chosen matcher, as stage 8
// with full = true computes it; no segmentation needed, no right-reference
// map. Its parameters are stage 8's without "full".
const ParamSpecList& wholeImageDisparitySpecs();
void matchWholeImage(StageContext& c, StereoFrame& f);

using StereoPipeline = Pipeline<StereoFrame>;
const StereoPipeline& stereoPipeline();

// The results JSON of a run: masks' pixel counts and boxes per image, the
// disparity's median on the segment per direction, points.
nlohmann::json stereoResultsJson(const StereoFrame& f, const RunReport& report);

}  // namespace orchard::stereo
