#pragma once
// The stereo pipeline's synthetic scene (`synth stereo`): one trunk standing
// in grass under a blue sky, seen by a rectified stereo pair. The ground
// recedes to the horizon (its disparity falls from the trunk's at the trunk's
// base to 0 at the horizon), the sky is at infinity (disparity 0), and the
// trunk is a textured dark bar at one disparity: the ISCC 2019 setting with
// exact truth. Written in the ISCC layout (X_ref.png, X_tar.png, X_ref_r_b.png
// masks, X_ref_r.png cut-outs, disparity_maps/X_ref_d.png) so the naming rules
// find everything.
#include <cstdint>
#include <opencv2/core.hpp>
#include <string>

#include "framework/pipeline_interface.h"

namespace orchard::stereo {

struct StereoTrunkOptions {
  std::uint64_t seed = 1;
  int width = 384, height = 288;
  double disparity = 24;    // px, the trunk's
  double trunkWidth = 48;   // px in the left image
  double horizon = 0.45;    // row of the horizon / height
  double base = 0.8;        // row of the trunk's base / height
  double noise = 3;         // grey levels of sensor noise
};

struct SyntheticStereo {
  cv::Mat left, right;   // CV_8UC3
  cv::Mat mask[2];       // 255 = trunk
  cv::Mat cutout[2];     // the trunk's pixels on black
  cv::Mat disparity[2];  // CV_32F, the trunk's disparity on the trunk, NaN elsewhere (ISCC truth)
  cv::Mat dense[2];      // CV_32F, the true disparity of every pixel
};
SyntheticStereo renderStereoTrunk(const StereoTrunkOptions& o);

// Writes the scene under `dir` as NAME_ref.png ... (see above); returns the
// first image's path.
std::string writeStereoScene(const SyntheticStereo& s, const std::string& dir, const std::string& name);

SceneWriter stereoTrunkSceneWriter();

}  // namespace orchard::stereo
