#pragma once
// A synthetic orchard seen by a stereo rig: the textured, lit left and right
// images a stereo camera would record, with the exact disparity, the exact
// depth and the trunk masks as ground truth (issue 15). The left camera is
// the scene's VirtualCamera, so the scene's cloud and trunk truth are the
// ones renderOrchard gives for the same options.
//
// Images are BGR, 8 bit. Every surface carries a procedural texture fixed in
// the world (bark streaks, soil, grass, leaves), so both cameras see the same
// pattern on it; the sun lights it (Lambert) and casts shadows; each image
// gets its own exposure gain and sensor noise. The sky lies at infinity: it
// has no truth, as in the stereo benchmarks. Foliage and grass, stochastic
// volumes in renderOrchard, are fixed 2 cm voxels here so that both cameras
// see the same leaves; the images therefore differ from the scene's cloud in
// the canopy and the grass (`labels` is what the images show).
//
// Not modelled: lens distortion, motion blur, rolling shutter, auto-exposure
// over time, specular bark.
#include <cstdint>
#include <opencv2/core.hpp>

#include "synth/orchard_scene.h"

namespace orchard {

struct StereoRig {
  double baseline = 0.12;  // m: the right camera lies this far to the left camera's right
  // The right camera's small, calibrated misalignment (a home-built rig):
  // rotation about its optical axes and an offset of its centre, beyond the
  // baseline. All zero: a rectified pair (the ZED's).
  double rollDeg = 0, pitchDeg = 0, yawDeg = 0;
  double offsetDown = 0, offsetForward = 0;  // m
  // Light and exposure.
  double sunAzimuthDeg = 140;  // from the rows' direction (world x), counter-clockwise
  double sunElevationDeg = 40;
  double rightGain = 0.96;  // the right image's exposure relative to the left's
  double noiseSigma = 2;    // grey levels of sensor noise per channel

  bool rectified() const {
    return rollDeg == 0 && pitchDeg == 0 && yawDeg == 0 && offsetDown == 0 && offsetForward == 0;
  }
  static StereoRig zed();        // 12 cm, rectified
  static StereoRig homeBuilt();  // 20 cm, misaligned by a few tenths of a degree
};

struct StereoOrchardFrame {
  SyntheticFrame scene;         // the left camera's frame: cloud (with the sensor's noise), truth, labels
  cv::Mat left, right;          // CV_8UC3 BGR, as recorded (unrectified for a misaligned rig)
  // Truth on the rectified left image: the left image itself for a rectified
  // rig, else the image stereoRectify (CALIB_ZERO_DISPARITY, alpha 0, same
  // size) makes of it, which is how the calibration is read back.
  cv::Mat disparity;            // CV_32F px, f B / z; NaN on the sky and beyond the traced world
  cv::Mat rightDisparity;       // CV_32F, of the rectified right image (positive, same convention)
  cv::Mat depth;                // CV_32F m along the rectified left optical axis; NaN on the sky
  cv::Mat trunkMask, rightTrunkMask;  // CV_8U, 255 on trunk pixels (rectified images)
  cv::Mat labels;                     // CV_8U SynthLabel per pixel of the rectified left image
  // Calibration. Intrinsics of both cameras (no distortion; OpenCV pixel
  // centres). R, T take left-optical coordinates to right-optical ones
  // (stereoCalibrate's convention).
  cv::Matx33d K;
  cv::Matx33d R = cv::Matx33d::eye();
  cv::Vec3d T;
  // The rectified pair: focal length, principal point and baseline in which
  // `disparity` is expressed; R1 maps left-optical to rectified-left axes.
  double focal = 0, cx = 0, cy = 0, rectBaseline = 0;
  cv::Matx33d R1 = cv::Matx33d::eye();
};

// Deterministic: the same options and rig give the same images.
StereoOrchardFrame renderStereoOrchard(const OrchardSceneOptions& options, const StereoRig& rig);

// Writes the frame under `dir` in the left/right layout the stereo pipeline
// reads (README, "Stereo pairs"): left.png, right.png, calib.yml (P1 P2 for a
// rectified rig, K1 D1 K2 D2 R T otherwise), left_disp.pfm, right_disp.pfm,
// left_mask.png, right_mask.png, left_depth.pfm (m), and left.truth.json with
// the trunks. Atomic per file; returns the left image's path.
std::string writeStereoOrchard(const StereoOrchardFrame& frame, const std::string& dir);

}  // namespace orchard
