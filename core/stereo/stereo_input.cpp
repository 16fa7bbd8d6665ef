#include "stereo/stereo_input.h"
#include "io/bag/bag_frames.h"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "framework/errors.h"
#include "framework/image_file.h"
#include "io/disparity_io.h"

namespace orchard::stereo {
namespace {

void requireSize(const cv::Mat& m, cv::Size size, const std::string& path, const std::string& of) {
  if (m.size() != size)
    throw IoError(path, std::to_string(m.cols) + "x" + std::to_string(m.rows) + ", but " + of + " is " +
                            std::to_string(size.width) + "x" + std::to_string(size.height));
}

cv::Mat readMask(const std::string& path) {
  // IMREAD_UNCHANGED keeps a palette PNG's indices expanded to colour (0/255
  // in channel 0 for Pandora's occlusion mask); anti-aliased edges: > 127.
  cv::Mat m = readImageFile(path, cv::IMREAD_UNCHANGED);
  if (m.empty()) throw IoError(path, "cannot read the mask");
  if (m.channels() > 1) cv::extractChannel(m, m, 0);
  if (m.depth() != CV_8U) m.convertTo(m, CV_8U, m.depth() == CV_16U ? 1.0 / 256 : 1.0);
  return m > 127;
}

}  // namespace

cv::Mat readImageBgr(const std::string& path) {
  if (bag::isBagFrameRef(path)) return bag::readBagColorImage(path);
  cv::Mat img;
  try {
    img = readImageFile(path, cv::IMREAD_COLOR);  // RGBA (two ISCC cut-outs) and grey become BGR
  } catch (const cv::Exception&) {
  }
  if (img.empty()) throw IoError(path, "cannot read the image (PNG, JPEG, TIFF, 8-bit colour or grey)");
  return img;
}

StereoInput loadStereoInput(const std::string& first, const std::string& right, const std::string& calibration,
                            bool findTruth, std::vector<std::string>* filesRead) {
  StereoInput in;
  in.name = first;
  in.files = findStereoFiles(first, right, calibration);
  const auto read = [&](const std::string& path) {
    if (filesRead) filesRead->push_back(path);
  };
  in.leftRaw = readImageBgr(in.files.left);
  read(in.files.left);
  in.rightRaw = readImageBgr(in.files.right);
  read(in.files.right);
  requireSize(in.rightRaw, in.leftRaw.size(), in.files.right, "its partner " + in.files.left);
  in.left = in.leftRaw, in.right = in.rightRaw;
  if (!in.files.calibration.empty()) {
    StereoCalibration c = readStereoCalibration(in.files.calibration);
    read(in.files.calibration);
    if (c.needsRectification) {
      const Rectification r = rectificationFor(c, in.leftRaw.size());
      rectifyPair(r, in.leftRaw, in.rightRaw, in.left, in.right);
      c.focal = r.focal, c.cx = r.cx, c.cy = r.cy, c.baseline = r.baseline, c.doffs = 0;
      in.rectified = true;
    }
    in.calibration = c;
  }
  if (!findTruth) return in;
  const StereoFiles& f = in.files;
  const cv::Size size = in.leftRaw.size();
  const auto mask = [&](const std::string& path, cv::Mat& out) {
    if (path.empty()) return;
    out = readMask(path);
    read(path);
    requireSize(out, size, path, "the image " + f.left);
  };
  mask(f.leftMask, in.truth.mask[0]);
  mask(f.rightMask, in.truth.mask[1]);
  mask(f.leftNonOccluded, in.truth.nonOccluded);
  const auto cutout = [&](const std::string& path, cv::Mat& out) {
    if (path.empty()) return;
    out = readImageBgr(path);
    read(path);
    requireSize(out, size, path, "the image " + f.left);
  };
  cutout(f.leftCutout, in.truth.cutout[0]);
  cutout(f.rightCutout, in.truth.cutout[1]);
  const auto disparity = [&](const std::string& path, cv::Mat& out) {
    if (path.empty()) return;
    out = readDisparity(path, f.disparityScale8);
    read(path);
    requireSize(out, size, path, "the image " + f.left);
  };
  disparity(f.leftDisparity, in.truth.disparity[0]);
  disparity(f.rightDisparity, in.truth.disparity[1]);
  if (!f.leftAllDisparity.empty()) {
    // KITTI: disp_noc (scored as "non-occluded") and disp_occ ("all"). The
    // left map becomes disp_occ; its valid pixels that disp_noc lacks are the
    // occluded ones.
    cv::Mat all;
    disparity(f.leftAllDisparity, all);
    if (!in.truth.disparity[0].empty()) {
      cv::Mat noc = in.truth.disparity[0];
      in.truth.nonOccluded = (noc == noc) & (noc > 0);  // NaN != NaN
    }
    in.truth.disparity[0] = all;
  }
  const cv::Mat& d = in.truth.disparity[0];
  if (!d.empty()) {
    const double valid = cv::countNonZero((d == d) & (d > 0)) / static_cast<double>(d.total());
    in.truth.denseDisparity = f.layout == StereoLayout::Middlebury2003 || f.layout == StereoLayout::Middlebury2014 ||
                              f.layout == StereoLayout::Kitti || (f.layout != StereoLayout::Iscc && valid > 0.5);
  }
  return in;
}

}  // namespace orchard::stereo
