// writeStereoOrchard: a rendered stereo orchard in the left/right layout.
#include <filesystem>
#include <opencv2/core/persistence.hpp>

#include "annotation/frame_truth.h"
#include "framework/atomic_file.h"
#include "framework/errors.h"
#include "framework/image_file.h"
#include "io/disparity_io.h"
#include "synth/stereo_orchard.h"

namespace orchard {
namespace fs = std::filesystem;

namespace {

// OpenCV FileStorage YAML, the form readStereoCalibration reads: P1 P2 when
// the pair is rectified (stereoRectify's output), else K1 D1 K2 D2 R T
// (stereoCalibrate's), which the reader rectifies. Metres.
std::string calibrationYaml(const StereoOrchardFrame& f) {
  cv::FileStorage out(".yml", cv::FileStorage::WRITE | cv::FileStorage::MEMORY);
  out << "image_width" << f.left.cols << "image_height" << f.left.rows;
  if (cv::Matx33d(f.R) == cv::Matx33d::eye() && f.T[1] == 0 && f.T[2] == 0) {
    const cv::Matx34d P1(f.focal, 0, f.cx, 0, 0, f.focal, f.cy, 0, 0, 0, 1, 0);
    const cv::Matx34d P2(f.focal, 0, f.cx, -f.focal * f.rectBaseline, 0, f.focal, f.cy, 0, 0, 0, 1, 0);
    out << "P1" << cv::Mat(P1) << "P2" << cv::Mat(P2);
  } else {
    const cv::Mat D = cv::Mat::zeros(1, 5, CV_64F);
    out << "K1" << cv::Mat(f.K) << "D1" << D << "K2" << cv::Mat(f.K) << "D2" << D;
    out << "R" << cv::Mat(f.R) << "T" << cv::Mat(f.T);
  }
  return out.releaseAndGetString();
}

}  // namespace

std::string writeStereoOrchard(const StereoOrchardFrame& f, const std::string& dir) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (!fs::is_directory(dir)) throw IoError(dir, "cannot create the stereo folder");
  const fs::path d(dir);
  auto at = [&](const char* name) { return (d / name).string(); };
  writePngAtomically(at("left.png"), f.left);
  writePngAtomically(at("right.png"), f.right);
  writeFileAtomically(at("calib.yml"), calibrationYaml(f));
  writeDisparity(f.disparity, at("left_disp.pfm"));
  writeDisparity(f.rightDisparity, at("right_disp.pfm"));
  writeDisparity(f.depth, at("left_depth.pfm"));
  writePngAtomically(at("left_mask.png"), f.trunkMask);
  writePngAtomically(at("right_mask.png"), f.rightTrunkMask);
  // The sidecar last: a folder with it is complete.
  saveFrameTruth(f.scene.truth, at("left.truth.json"));
  return at("left.png");
}

}  // namespace orchard
