// Reading stereo calibrations (three formats), rectification and
// disparity -> points (stereo_calibration.h).
#include "stereo/stereo_calibration.h"
#include "io/bag/bag_frames.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>
#include <sstream>

#include "framework/errors.h"
#include "framework/calibration_tree.h"
#include "framework/input_limits.h"

namespace orchard::stereo {
namespace {

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return std::tolower(c); });
  return s;
}

// "key: v v v" or "key=v" lines; brackets and semicolons are separators.
std::map<std::string, std::vector<double>> keyValueLines(const std::string& path) {
  requireRegularFile(path);
  std::ifstream in(path);
  if (!in) throw IoError(path, "cannot open the calibration");
  std::map<std::string, std::vector<double>> out;
  std::string line;
  while (std::getline(in, line)) {
    const std::size_t sep = line.find_first_of(":=");
    if (sep == std::string::npos) continue;
    std::string key = line.substr(0, sep), rest = line.substr(sep + 1);
    key.erase(std::remove_if(key.begin(), key.end(), ::isspace), key.end());
    std::replace_if(rest.begin(), rest.end(), [](char c) { return c == '[' || c == ']' || c == ';' || c == ','; }, ' ');
    std::istringstream s(rest);
    std::vector<double> values;
    double v;
    while (s >> v) values.push_back(v);
    if (!values.empty()) out[key] = values;
  }
  return out;
}

const std::vector<double>& field(const std::map<std::string, std::vector<double>>& kv, const std::string& key,
                                 std::size_t count, const std::string& path) {
  const auto it = kv.find(key);
  if (it == kv.end()) throw IoError(path, "calibration has no " + key);
  if (it->second.size() < count)
    throw IoError(path, key + " has " + std::to_string(it->second.size()) + " numbers, " + std::to_string(count) +
                            " expected");
  return it->second;
}

void requireCamera(const StereoCalibration& c, const std::string& path) {
  if (!(c.focal > 0) || !std::isfinite(c.cx) || !std::isfinite(c.cy))
    throw IoError(path, "calibration: the focal length must be positive");
  if (!(std::abs(c.baseline) > 0) || !std::isfinite(c.baseline))
    throw IoError(path, "calibration: the baseline must be non-zero");
}

StereoCalibration readMiddlebury(const std::string& path) {
  const auto kv = keyValueLines(path);
  const auto& cam0 = field(kv, "cam0", 9, path);
  StereoCalibration c;
  c.focal = cam0[0], c.cx = cam0[2], c.cy = cam0[5];
  c.baseline = field(kv, "baseline", 1, path)[0] / 1000.0;  // mm
  if (kv.count("doffs")) c.doffs = kv.at("doffs")[0];
  else if (kv.count("cam1")) c.doffs = field(kv, "cam1", 9, path)[2] - c.cx;
  return c;
}

StereoCalibration readKitti(const std::string& path, const std::string& pair) {
  const auto kv = keyValueLines(path);
  const bool colour = pair != "0-1";
  const std::string l = colour ? "2" : "0", r = colour ? "3" : "1";
  const bool v2015 = kv.count("P_rect_0" + l) > 0;
  const auto& pl = field(kv, v2015 ? "P_rect_0" + l : "P" + l, 12, path);
  const auto& pr = field(kv, v2015 ? "P_rect_0" + r : "P" + r, 12, path);
  StereoCalibration c;
  c.kittiPair = pair;
  c.focal = pl[0], c.cx = pl[2], c.cy = pl[6];
  // P = K [I | t]: the x-translation of each camera is P(0,3) / fx.
  c.baseline = (pl[3] - pr[3]) / pl[0];
  c.doffs = pl[2] - pr[2];
  return c;
}

cv::Mat readMat(const CalibNode& root, const std::string& key, const std::string& path, bool required) {
  cv::Mat m = calibMatrix(root, key, path);  // rows x cols checked against the data
  if (m.empty() && required) throw IoError(path, "calibration has no " + key);
  if (m.channels() != 1) throw IoError(path, key + " must have one channel");
  return m;
}

StereoCalibration readOpenCv(const std::string& path) {
  StereoCalibration c;
  const CalibNode root = readCalibrationFile(path, "OpenCV YAML/XML calibration");
  const double unit = lower(calibString(root, "units").value_or("m")) == "mm" ? 1e-3 : 1.0;
  const cv::Mat p1 = readMat(root, "P1", path, false), p2 = readMat(root, "P2", path, false);
  if (!p1.empty() && !p2.empty()) {
    // 3x4 exactly: at<double>(1, 2) of a 1x12 matrix would read past its end.
    if (p1.rows != 3 || p1.cols != 4 || p2.rows != 3 || p2.cols != 4) throw IoError(path, "P1 and P2 must be 3x4");
    c.focal = p1.at<double>(0, 0), c.cx = p1.at<double>(0, 2), c.cy = p1.at<double>(1, 2);
    c.baseline = (p1.at<double>(0, 3) - p2.at<double>(0, 3)) / c.focal * unit;
    c.doffs = p1.at<double>(0, 2) - p2.at<double>(0, 2);
    return c;
  }
  c.K1 = readMat(root, "K1", path, true), c.D1 = readMat(root, "D1", path, true);
  c.K2 = readMat(root, "K2", path, true), c.D2 = readMat(root, "D2", path, true);
  c.R = readMat(root, "R", path, true), c.T = readMat(root, "T", path, true);
  if (c.K1.rows != 3 || c.K1.cols != 3 || c.K2.rows != 3 || c.K2.cols != 3) throw IoError(path, "K1 and K2 must be 3x3");
  if (c.R.total() != 9) throw IoError(path, "R must be 3x3");
  if (c.T.total() != 3) throw IoError(path, "T must have 3 numbers");
  c.T = c.T.reshape(1, 3) * unit;
  c.needsRectification = true;
  c.focal = c.K1.at<double>(0, 0), c.cx = c.K1.at<double>(0, 2), c.cy = c.K1.at<double>(1, 2);
  c.baseline = -c.T.at<double>(0);  // refined by rectificationFor
  return c;
}

}  // namespace

StereoCalibration readStereoCalibration(const std::string& path, const std::string& kittiPair) {
  if (bag::isBagFrameRef(path)) {  // the rectified rig of the left and right CameraInfos
    const bag::StereoRig rig = bag::readBagStereoRig(path);
    StereoCalibration c;
    c.source = path;
    c.focal = rig.focal, c.cx = rig.cx, c.cy = rig.cy, c.baseline = rig.baseline;
    return c;
  }
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw IoError(path, "no such calibration file");
  requireRegularFile(path);
  const std::string ext = lower(std::filesystem::path(path).extension().string());
  StereoCalibration c;
  if (ext == ".yaml" || ext == ".yml" || ext == ".xml" || ext == ".json") {
    c = readOpenCv(path);
  } else {
    std::ifstream in(path);
    std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    if (text.find("cam0") != std::string::npos) c = readMiddlebury(path);
    else if (text.find("P0") != std::string::npos || text.find("P_rect_0") != std::string::npos)
      c = readKitti(path, kittiPair);
    else
      throw IoError(path, "not a stereo calibration (OpenCV YAML/XML, KITTI calib text or Middlebury calib.txt)");
  }
  c.source = path;
  requireCamera(c, path);
  return c;
}

Rectification rectificationFor(const StereoCalibration& c, cv::Size size) {
  Rectification r;
  if (!c.needsRectification) return r;
  try {
    cv::stereoRectify(c.K1, c.D1, c.K2, c.D2, size, c.R, c.T, r.R1, r.R2, r.P1, r.P2, r.Q,
                      cv::CALIB_ZERO_DISPARITY, 0, size);
    cv::initUndistortRectifyMap(c.K1, c.D1, r.R1, r.P1, size, CV_32FC1, r.leftX, r.leftY);
    cv::initUndistortRectifyMap(c.K2, c.D2, r.R2, r.P2, size, CV_32FC1, r.rightX, r.rightY);
  } catch (const cv::Exception& e) {
    throw IoError(c.source, std::string("cannot rectify with this calibration: ") + e.err);
  }
  r.focal = r.P1.at<double>(0, 0), r.cx = r.P1.at<double>(0, 2), r.cy = r.P1.at<double>(1, 2);
  r.baseline = -r.P2.at<double>(0, 3) / r.P2.at<double>(0, 0);
  return r;
}

void rectifyPair(const Rectification& r, const cv::Mat& left, const cv::Mat& right, cv::Mat& leftOut,
                 cv::Mat& rightOut) {
  if (r.leftX.empty()) {
    leftOut = left, rightOut = right;
    return;
  }
  cv::remap(left, leftOut, r.leftX, r.leftY, cv::INTER_LINEAR, cv::BORDER_CONSTANT);
  cv::remap(right, rightOut, r.rightX, r.rightY, cv::INTER_LINEAR, cv::BORDER_CONSTANT);
}

PointCloud disparityToCloud(const cv::Mat& disparity, const cv::Mat& leftBgr, const StereoCalibration& c,
                            const cv::Mat& mask) {
  CV_Assert(disparity.type() == CV_32F);
  PointCloud cloud;
  cloud.width = disparity.cols, cloud.height = disparity.rows;
  cloud.points.assign(disparity.total(), Eigen::Vector3f::Constant(std::numeric_limits<float>::quiet_NaN()));
  const bool colour = !leftBgr.empty() && leftBgr.size() == disparity.size() && leftBgr.type() == CV_8UC3;
  if (colour) cloud.rgb.assign(disparity.total(), 0);
  const double fb = c.focal * std::abs(c.baseline);
  for (int y = 0; y < disparity.rows; ++y)
    for (int x = 0; x < disparity.cols; ++x) {
      const float d = disparity.at<float>(y, x);
      const std::size_t i = static_cast<std::size_t>(y) * disparity.cols + x;
      if (colour) {
        const cv::Vec3b b = leftBgr.at<cv::Vec3b>(y, x);
        cloud.rgb[i] = (std::uint32_t(b[2]) << 16) | (std::uint32_t(b[1]) << 8) | b[0];
      }
      if (!(d + c.doffs > 0) || (!mask.empty() && !mask.at<std::uint8_t>(y, x))) continue;
      const double z = fb / (d + c.doffs);
      const double xo = (x - c.cx) * z / c.focal, yo = (y - c.cy) * z / c.focal;  // optical: x right, y down
      cloud.points[i] = Eigen::Vector3f(static_cast<float>(z), static_cast<float>(-xo), static_cast<float>(-yo));
    }
  return cloud;
}

}  // namespace orchard::stereo
