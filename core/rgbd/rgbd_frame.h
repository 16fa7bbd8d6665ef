#pragma once
// An RGB-D frame: a colour image, a depth image registered to it (same size,
// same pixel grid) and the pinhole intrinsics of the colour camera. The camera
// frame is OpenCV's: x right, y down, z forward (metres).
//
// Shared by the RGB-D readers (core/rgbd), the synthetic apple trees
// (core/synth) and the apple pipeline (core/apples).
#include <Eigen/Core>
#include <opencv2/core/mat.hpp>
#include <string>

namespace orchard {

struct CameraIntrinsics {
  double fx = 0, fy = 0;  // focal lengths, pixels
  double cx = 0, cy = 0;  // principal point, pixels
  int width = 0, height = 0;
  double depthUnitM = 0.001;  // metres per depth count (Azure Kinect / Kinect: mm)

  // Pixel (u, v) at depth z (m) -> camera-frame point.
  Eigen::Vector3f unproject(double u, double v, double z) const {
    return {static_cast<float>((u - cx) * z / fx), static_cast<float>((v - cy) * z / fy),
            static_cast<float>(z)};
  }
  // Camera-frame point -> pixel (u, v); z must be > 0.
  Eigen::Vector2d project(const Eigen::Vector3d& p) const {
    return {fx * p.x() / p.z() + cx, fy * p.y() / p.z() + cy};
  }
};

struct RgbdFrame {
  cv::Mat color;  // CV_8UC3, BGR (as OpenCV reads and writes images)
  cv::Mat depth;  // CV_16UC1, raw counts (x intrinsics.depthUnitM = metres); 0 = no depth
  CameraIntrinsics intrinsics;
  std::string source;  // file the frame came from, for messages
};

}  // namespace orchard
