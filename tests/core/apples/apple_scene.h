#pragma once
// Synthetic RGB-D frames for the apple tests and benchmarks: spheres (fruits)
// in front of a leafy background plane, ray-cast exactly through a pinhole
// camera, depth quantised to 1 mm, optional Gaussian depth noise (seeded).
#include <cmath>
#include <memory>
#include <vector>

#include <opencv2/core.hpp>

#include "framework/rng.h"
#include "rgbd/rgbd_frame.h"

namespace orchard::testing {

struct SceneSphere {
  Eigen::Vector3d centre;
  double radius;
  cv::Vec3b bgr{40, 30, 200};  // a red apple
};

struct SceneOptions {
  int width = 640, height = 480;
  double f = 525;              // Kinect-like VGA
  double backgroundZ = 1.5;    // leaf plane; <= 0: no background (no depth)
  double depthNoise = 0;       // m, sigma
  std::uint64_t seed = 1;
};

inline CameraIntrinsics sceneIntrinsics(const SceneOptions& o) {
  CameraIntrinsics k;
  k.fx = k.fy = o.f;
  k.cx = 0.5 * o.width - 0.5;
  k.cy = 0.5 * o.height - 0.5;
  k.width = o.width;
  k.height = o.height;
  k.depthUnitM = 0.001;
  return k;
}

inline std::shared_ptr<RgbdFrame> renderScene(const std::vector<SceneSphere>& spheres, const SceneOptions& o) {
  auto f = std::make_shared<RgbdFrame>();
  f->intrinsics = sceneIntrinsics(o);
  f->source = "synthetic";
  f->color = cv::Mat(o.height, o.width, CV_8UC3);
  f->depth = cv::Mat(o.height, o.width, CV_16UC1, cv::Scalar(0));
  Rng rng(o.seed);
  const auto& k = f->intrinsics;
  for (int v = 0; v < o.height; ++v)
    for (int u = 0; u < o.width; ++u) {
      const Eigen::Vector3d d((u - k.cx) / k.fx, (v - k.cy) / k.fy, 1.0);
      double best = o.backgroundZ > 0 ? o.backgroundZ : 1e9;
      // Leaves: green with a texture that never passes the red filter.
      cv::Vec3b colour(static_cast<std::uint8_t>(40 + (u * 7 + v * 3) % 30), static_cast<std::uint8_t>(120 + (u + v) % 60), 50);
      for (const auto& s : spheres) {
        // |t d - c|^2 = r^2 with d.z = 1, so t is the depth z.
        const double a = d.squaredNorm(), b = -2 * d.dot(s.centre), c = s.centre.squaredNorm() - s.radius * s.radius;
        const double disc = b * b - 4 * a * c;
        if (disc < 0) continue;
        const double t = (-b - std::sqrt(disc)) / (2 * a);
        if (t > 0 && t < best) best = t, colour = s.bgr;
      }
      f->color.at<cv::Vec3b>(v, u) = colour;
      if (best < 1e8) {
        const double z = best + (o.depthNoise > 0 ? o.depthNoise * rng.normal() : 0);
        f->depth.at<std::uint16_t>(v, u) = static_cast<std::uint16_t>(std::lround(std::max(0.0, z) * 1000));
      }
    }
  return f;
}

}  // namespace orchard::testing
