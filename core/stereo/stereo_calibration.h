#pragma once
// A stereo rig's calibration, read from the forms users have:
//  * OpenCV FileStorage YAML/XML from stereoCalibrate (K1 D1 K2 D2 R T: the
//    pair is rectified here) or from stereoRectify (P1 P2, optionally Q: the
//    pair is taken as rectified). Lengths in metres unless a top-level
//    "units: mm" says millimetres.
//  * KITTI calib text: P0..P3 (2012) or P_rect_00..P_rect_03 (2015), metres.
//  * Middlebury calib.txt: cam0, cam1, doffs, baseline (mm).
// IoError naming the file (and the missing or bad field) when unreadable.
#include <opencv2/core.hpp>
#include <string>

#include "framework/cloud.h"

namespace orchard::stereo {

struct StereoCalibration {
  std::string source;  // the file
  // The rectified left camera: what disparity is converted with.
  double focal = 0, cx = 0, cy = 0;  // px
  double baseline = 0;               // m
  double doffs = 0;                  // px: x-offset of the two principal points (Middlebury)
  // An unrectified rig (stereoCalibrate's output): rectification is needed.
  bool needsRectification = false;
  cv::Mat K1, D1, K2, D2, R, T;
  // KITTI holds four cameras; which pair this is read for ("0-1" grey, "2-3" colour).
  std::string kittiPair = "2-3";
};

// kittiPair chooses P0/P1 or P2/P3 for KITTI files.
StereoCalibration readStereoCalibration(const std::string& path, const std::string& kittiPair = "2-3");

// The maps that rectify an unrectified pair of `size` (stereoRectify with
// alpha 0 and initUndistortRectifyMap), and the rectified camera they give.
struct Rectification {
  cv::Mat leftX, leftY, rightX, rightY;  // CV_32F maps
  cv::Mat R1, R2, P1, P2, Q;
  double focal = 0, cx = 0, cy = 0, baseline = 0;
};
Rectification rectificationFor(const StereoCalibration& calib, cv::Size size);
void rectifyPair(const Rectification& r, const cv::Mat& left, const cv::Mat& right, cv::Mat& leftOut,
                 cv::Mat& rightOut);

// Disparity (px, NaN or <= 0: none) of the rectified left image to points in
// the camera's body frame (REP-103: x forward, y left, z up; metres), coloured
// from `leftBgr`; only where `mask` is non-zero (empty: everywhere). Z =
// focal baseline / (d + doffs). Organized: one point per pixel, NaN where none.
PointCloud disparityToCloud(const cv::Mat& disparity, const cv::Mat& leftBgr, const StereoCalibration& calib,
                            const cv::Mat& mask = cv::Mat());

}  // namespace orchard::stereo
