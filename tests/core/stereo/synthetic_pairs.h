#pragma once
// Synthetic stereo pairs whose disparity is known exactly, shared by the
// matcher tests: seeded random texture; a textured foreground (the mask) at
// disparity 12 in front of a background at 20.
#include <cstdint>
#include <opencv2/imgproc.hpp>

#include "stereo/matchers/stereo_matcher.h"

namespace orchard::stereo::testing_pairs {

constexpr int kW = 160, kH = 120, kD = 12;

// Seeded colour texture, slightly blurred so that windows see structure
// rather than independent noise (and interpolation stays meaningful).
inline cv::Mat texture(int w, int h, uint64_t seed) {
  cv::Mat t(h, w, CV_8UC3);
  cv::RNG rng(seed);
  rng.fill(t, cv::RNG::UNIFORM, 0, 256);
  cv::GaussianBlur(t, t, cv::Size(3, 3), 0.8);
  return t;
}

struct Pair {
  cv::Mat left, right;
};

// Left: the foreground where `mask` is set, the background elsewhere; right:
// the foreground shifted by 12, the background by 20 (it hides a band of
// 8 px of background right of the foreground's left-image outline).
inline Pair layeredPair(const cv::Mat& mask) {
  cv::Mat fg = texture(kW + 20, kH, 31), bg = texture(kW + 20, kH, 32);
  fg.convertTo(fg, CV_8U, 0.3, 0.7 * 128);
  Pair p{cv::Mat(kH, kW, CV_8UC3), cv::Mat(kH, kW, CV_8UC3)};
  for (int y = 0; y < kH; ++y)
    for (int x = 0; x < kW; ++x) {
      p.left.at<cv::Vec3b>(y, x) = mask.at<uchar>(y, x) ? fg.at<cv::Vec3b>(y, x) : bg.at<cv::Vec3b>(y, x);
      const int xf = x + 12;  // the foreground, nearer, hides the background
      p.right.at<cv::Vec3b>(y, x) =
          xf < kW && mask.at<uchar>(y, xf) ? fg.at<cv::Vec3b>(y, xf) : bg.at<cv::Vec3b>(y, x + 20);
    }
  return p;
}

inline MatchInput input(const cv::Mat& reference, const cv::Mat& target, int numDisparities = 32) {
  MatchInput in;
  in.reference = reference;
  in.target = target;
  in.numDisparities = numDisparities;
  return in;
}

}  // namespace orchard::stereo::testing_pairs
