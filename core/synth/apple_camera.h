#pragma once
// The virtual Kinect-like RGB-D camera over a synthetic apple tree
// (apple_tree.h): one exact ray per pixel (z-buffered ray casting of spheres,
// thin ellipsoid leaves and capsule wood), shaded colour, then the sensor's
// artefacts (see AppleCamera), and ground truth completed from what the
// camera saw: visibility and image box per apple.
#include <cstdint>
#include <vector>

#include <opencv2/core/mat.hpp>

#include "annotation/apple_truth.h"
#include "rgbd/rgbd_frame.h"
#include "synth/apple_tree.h"

namespace orchard {

// What each pixel's ray hit (SyntheticAppleFrame::labels). Values >= 1 are
// apples: label k is truth[k - 1].
enum AppleSceneLabel : int {
  kAppleLabelNone = 0,     // nothing (open sky)
  kAppleLabelLeaf = -1,
  kAppleLabelBranch = -2,  // trunks, branches, spurs, stems
  kAppleLabelTrellis = -3, // wires and posts
  kAppleLabelGround = -4,
  kAppleLabelBackRow = -5, // the next row's canopy, far behind
  kAppleLabelHiddenApple = -6,  // an apple too hidden to be in the truth
};

struct SyntheticAppleFrame {
  RgbdFrame frame;
  // The scene's apples with at least camera.minVisiblePixels visible pixels
  // (fewer: left out, their pixels labelled kAppleLabelHiddenApple), with
  // visibility (Full: >= camera.fullVisible of the projected disc, the part
  // outside the image counting as hidden) and the box of the visible pixels.
  AppleTruthList truth;
  cv::Mat labels;                  // CV_32SC1, AppleSceneLabel or apple k >= 1
  std::vector<int> visiblePixels;  // per truth entry: pixels labelled with it
  std::vector<int> discPixels;     // per truth entry: pixels whose ray meets the fruit, in or out of the image
};

// Square pixels, principal point at the image centre ((w-1)/2, (h-1)/2 in
// OpenCV's pixel-centre convention), depth in mm.
CameraIntrinsics appleCameraIntrinsics(const AppleCamera& camera);
// Depth noise sigma at depth z (m), 0 without noise.
double appleDepthSigma(const AppleCamera& camera, double z);

// Deterministic in (scene, camera, seed).
SyntheticAppleFrame renderAppleScene(const AppleScene& scene, const AppleCamera& camera, std::uint64_t seed);
// buildAppleTree + renderAppleScene with options.camera and options.seed.
SyntheticAppleFrame renderAppleTree(const AppleTreeOptions& options);

}  // namespace orchard
