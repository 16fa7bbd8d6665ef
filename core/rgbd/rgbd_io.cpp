#include "rgbd/rgbd_io.h"
#include "io/bag/bag_frames.h"

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <limits>
#include <nlohmann/json.hpp>
#include <regex>

#include "framework/atomic_file.h"
#include "framework/errors.h"
#include "framework/calibration_tree.h"
#include "framework/image_file.h"
#include "framework/input_limits.h"
#include "framework/json_fields.h"
#include "io/cloud_io.h"

namespace orchard {
namespace {

namespace fs = std::filesystem;

std::string lowerExt(const std::string& path) {
  std::string e = fs::path(path).extension().string();
  for (char& c : e) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return e;
}

std::string sizeText(int w, int h) { return std::to_string(w) + "x" + std::to_string(h); }

CameraIntrinsics intrinsicsFromJson(const std::string& path) {
  const nlohmann::json j = parseJsonStrict(readFile(path), path);
  if (!j.is_object()) throw IoError(path, "intrinsics must be a JSON object");
  auto number = [&](const char* key, bool required, double fallback) {
    if (!j.contains(key)) {
      if (required) throw IoError(path, std::string("missing key \"") + key + "\"");
      return fallback;
    }
    if (!j[key].is_number()) throw IoError(path, std::string("key \"") + key + "\" is not a number");
    return j[key].get<double>();
  };
  CameraIntrinsics k;
  k.fx = number("fx", true, 0);
  k.fy = number("fy", true, 0);
  k.cx = number("cx", true, 0);
  k.cy = number("cy", true, 0);
  const double w = number("width", true, 0), h = number("height", true, 0);
  if (w != std::floor(w) || h != std::floor(h) || w > 1e6 || h > 1e6 || w < 0 || h < 0)
    throw IoError(path, "width and height must be whole, non-negative pixel counts");
  k.width = static_cast<int>(w);
  k.height = static_cast<int>(h);
  k.depthUnitM = number("depth_unit_m", false, 0.001);
  return k;
}

// OpenCV FileStorage calibration (YAML, or XML with an opencv_storage root),
// or a ROS camera_info YAML (camera_matrix with rows, cols, data). Read by
// framework/calibration_tree, which never lets a declared size allocate.
CameraIntrinsics intrinsicsFromCalibration(const std::string& path) {
  const CalibNode root = readCalibrationFile(path, "OpenCV calibration file");
  CameraIntrinsics k;
  cv::Mat K;
  const char* matKey = nullptr;
  for (const char* key : {"camera_matrix", "K"}) {
    K = calibMatrix(root, key, path);
    if (!K.empty()) {
      matKey = key;
      break;
    }
  }
  if (!matKey) throw IoError(path, "missing key \"camera_matrix\" (or \"K\")");
  if (K.rows != 3 || K.cols != 3 || K.channels() != 1)
    throw IoError(path, std::string("\"") + matKey + "\" must be a 3x3 matrix");
  k.fx = K.at<double>(0, 0);
  k.fy = K.at<double>(1, 1);
  k.cx = K.at<double>(0, 2);
  k.cy = K.at<double>(1, 2);
  k.width = calibInt(root, "image_width", 0, 1000000, path);
  k.height = calibInt(root, "image_height", 0, 1000000, path);
  for (const char* key : {"depth_unit_m", "depth_unit", "depth_scale"})
    if (const std::optional<double> unit = calibNumber(root, key, path)) {
      k.depthUnitM = *unit;
      break;
    }
  return k;
}

// The PCL grabber's intrinsics XML (pcl/io/image_grabber): not FileStorage,
// plain tags. The colour camera's section is the one the depth is registered to.
CameraIntrinsics intrinsicsFromGrabberXml(const std::string& path, const std::string& text) {
  auto section = [&](const std::string& name) {
    const std::regex re("<" + name + ">([\\s\\S]*?)</" + name + ">");
    std::smatch m;
    return std::regex_search(text, m, re) ? m[1].str() : std::string();
  };
  auto tag = [&](const std::string& body, const std::string& sec, const std::string& name, bool required,
                 double fallback) {
    const std::regex re("<" + name + ">\\s*([-+0-9.eE]+)\\s*</" + name + ">");
    std::smatch m;
    if (!std::regex_search(body, m, re)) {
      if (required) throw IoError(path, "missing <" + sec + "><" + name + ">");
      return fallback;
    }
    try {
      return std::stod(m[1].str());
    } catch (const std::exception&) {
      throw IoError(path, "<" + sec + "><" + name + "> is not a number");
    }
  };
  const std::string rgb = section("rgb");
  if (rgb.empty()) throw IoError(path, "missing <rgb> section (PCL grabber intrinsics)");
  CameraIntrinsics k;
  k.fx = tag(rgb, "rgb", "focal_length_x", true, 0);
  k.fy = tag(rgb, "rgb", "focal_length_y", true, 0);
  k.cx = tag(rgb, "rgb", "principal_point_x", true, 0);
  k.cy = tag(rgb, "rgb", "principal_point_y", true, 0);
  const std::string depth = section("depth");
  k.depthUnitM = tag(depth, "depth", "z_multiplication_factor", false, 0.001);
  k.width = k.height = 0;  // taken from the images
  return k;
}

}  // namespace

void validateIntrinsics(const CameraIntrinsics& k, const std::string& path) {
  auto bad = [](double v) { return !std::isfinite(v); };
  if (bad(k.fx) || bad(k.fy) || k.fx <= 0 || k.fy <= 0)
    throw IoError(path, "focal lengths fx, fy must be positive (got " + std::to_string(k.fx) + ", " +
                            std::to_string(k.fy) + ")");
  if (k.width <= 0 || k.height <= 0)
    throw IoError(path, "image size must be positive (got " + sizeText(k.width, k.height) + ")");
  if (bad(k.cx) || bad(k.cy) || k.cx < 0 || k.cy < 0 || k.cx > k.width || k.cy > k.height)
    throw IoError(path, "principal point (" + std::to_string(k.cx) + ", " + std::to_string(k.cy) +
                            ") lies outside the " + sizeText(k.width, k.height) + " image");
  if (bad(k.depthUnitM) || k.depthUnitM <= 0 || k.depthUnitM > 1)
    throw IoError(path, "depth unit must be in (0, 1] m per count (got " + std::to_string(k.depthUnitM) + ")");
}

CameraIntrinsics loadIntrinsics(const std::string& path) {
  if (bag::isBagFrameRef(path)) {  // the CameraInfo recorded beside the image
    CameraIntrinsics k = bag::readBagIntrinsics(path);
    validateIntrinsics(k, path);
    return k;
  }
  if (!fs::exists(path)) throw IoError(path, "intrinsics file not found");
  requireRegularFile(path);
  const std::string ext = lowerExt(path);
  CameraIntrinsics k;
  if (ext == ".json") {
    k = intrinsicsFromJson(path);
  } else if (ext == ".yaml" || ext == ".yml") {
    k = intrinsicsFromCalibration(path);
  } else if (ext == ".xml") {
    const std::string text = readFile(path);
    if (text.find("<opencv_storage") != std::string::npos) k = intrinsicsFromCalibration(path);
    else return intrinsicsFromGrabberXml(path, text);  // size comes later, from the images
  } else {
    throw IoError(path, "unknown intrinsics format (expected .json, .yaml, .yml or .xml)");
  }
  validateIntrinsics(k, path);
  return k;
}

bool isImagePath(const std::string& path) {
  static const char* exts[] = {".png", ".jpg", ".jpeg", ".tif", ".tiff", ".bmp", ".ppm"};
  const std::string e = lowerExt(path);
  return std::any_of(std::begin(exts), std::end(exts), [&](const char* x) { return e == x; });
}

cv::Mat readDepthImage(const std::string& path) {
  if (bag::isBagFrameRef(path)) return bag::readBagDepthImage(path);  // the pair's depth message
  if (!fs::exists(path)) throw IoError(path, "depth image not found");
  cv::Mat m;
  try {
    m = readImageFile(path, cv::IMREAD_UNCHANGED | cv::IMREAD_ANYDEPTH);
  } catch (const cv::Exception& e) {
    throw IoError(path, "cannot decode depth image (" + std::string(e.err) + ")");
  }
  if (m.empty()) throw IoError(path, "cannot decode depth image");
  if (m.channels() != 1) throw IoError(path, "depth image must have one channel (has " + std::to_string(m.channels()) + ")");
  if (m.depth() == CV_8U) m.convertTo(m, CV_16U);
  if (m.depth() != CV_16U) throw IoError(path, "depth image must be 16-bit unsigned");
  return m;
}

cv::Mat readColorImage(const std::string& path) {
  if (bag::isBagFrameRef(path)) return bag::readBagColorImage(path);
  if (!fs::exists(path)) throw IoError(path, "colour image not found");
  requireRegularFile(path);
  if (!isImagePath(path)) {
    // An organized coloured cloud: its rgb field is the colour image.
    const PointCloud c = loadCloud(path);
    if (!c.hasColor()) throw IoError(path, "cloud has no colour");
    if (!c.isOrganized()) throw IoError(path, "cloud is not organized, so it holds no colour image");
    cv::Mat img(static_cast<int>(c.height), static_cast<int>(c.width), CV_8UC3);
    for (std::size_t i = 0; i < c.size(); ++i) {
      const std::uint32_t rgb = c.rgb[i];
      img.at<cv::Vec3b>(static_cast<int>(i / c.width), static_cast<int>(i % c.width)) =
          cv::Vec3b(rgb & 0xFF, (rgb >> 8) & 0xFF, (rgb >> 16) & 0xFF);
    }
    return img;
  }
  cv::Mat m;
  try {
    m = readImageFile(path, cv::IMREAD_UNCHANGED);
  } catch (const cv::Exception& e) {
    throw IoError(path, "cannot decode colour image (" + std::string(e.err) + ")");
  }
  if (m.empty()) throw IoError(path, "cannot decode colour image");
  if (m.depth() == CV_16U) m.convertTo(m, CV_8U, 1.0 / 257.0);
  if (m.depth() != CV_8U) throw IoError(path, "colour image must be 8 or 16 bits per channel");
  if (m.channels() == 1) cv::cvtColor(m, m, cv::COLOR_GRAY2BGR);
  else if (m.channels() == 4) cv::cvtColor(m, m, cv::COLOR_BGRA2BGR);
  else if (m.channels() != 3) throw IoError(path, "colour image must have 1, 3 or 4 channels");
  return m;
}

RgbdFrame readRgbdFrame(const std::string& colorPath, const std::string& depthPath,
                        const std::string& intrinsicsPath) {
  RgbdFrame f;
  f.source = colorPath;
  f.color = readColorImage(colorPath);
  f.depth = readDepthImage(depthPath);
  f.intrinsics = loadIntrinsics(intrinsicsPath);
  if (f.color.size() != f.depth.size())
    throw IoError(depthPath, "depth image is " + sizeText(f.depth.cols, f.depth.rows) + " but the colour image " +
                                 colorPath + " is " + sizeText(f.color.cols, f.color.rows) +
                                 "; the depth must be registered to the colour image");
  CameraIntrinsics& k = f.intrinsics;
  if (k.width == 0 && k.height == 0) {  // grabber XML: no size in the file
    k.width = f.color.cols;
    k.height = f.color.rows;
    validateIntrinsics(k, intrinsicsPath);
  }
  if (k.width != f.color.cols || k.height != f.color.rows)
    throw IoError(intrinsicsPath, "intrinsics are for a " + sizeText(k.width, k.height) + " image but " + colorPath +
                                      " is " + sizeText(f.color.cols, f.color.rows));
  return f;
}

RgbdPaths findRgbdCompanions(const std::string& framePath) {
  // A recording's RGB-D pair names both messages; the intrinsics are its CameraInfo.
  if (const auto ref = bag::parseBagFrameRef(framePath)) return {framePath, ref->second ? framePath : "", framePath};
  const fs::path p(framePath);
  const fs::path dir = p.parent_path();
  const std::string stem = p.stem().string();
  auto first = [&](std::initializer_list<std::string> names) -> std::string {
    for (const auto& n : names) {
      const fs::path c = dir / n;
      if (fs::is_regular_file(c)) return c.string();
    }
    return {};
  };
  auto endsWith = [&](const std::string& suffix) {
    return stem.size() > suffix.size() && stem.compare(stem.size() - suffix.size(), suffix.size(), suffix) == 0;
  };
  RgbdPaths out;
  out.color = framePath;
  std::string base = stem;
  if (endsWith("_C")) {
    base = stem.substr(0, stem.size() - 2);
    out.depth = first({base + "_D_depth_u16.png", base + "_depth.png", base + "_depth.tiff"});
  } else if (endsWith("_rgb")) {
    base = stem.substr(0, stem.size() - 4);
    out.depth = first({base + "_depth.tiff", base + "_depth.tif", base + "_depth.png"});
  }
  if (out.depth.empty()) out.depth = first({stem + "_depth.png", stem + "_depth.tiff", stem + "_depth.tif"});
  out.intrinsics = first({stem + ".intrinsics.json", stem + ".intrinsics.yaml", stem + ".intrinsics.yml",
                          base + ".intrinsics.json", base + ".xml", stem + ".xml", "intrinsics.json",
                          "intrinsics.yaml", "intrinsics.yml", "intrinsics.xml"});
  // A frame's own .xml is only intrinsics when it is not the frame itself.
  if (out.intrinsics == framePath) out.intrinsics.clear();
  return out;
}

PointCloud rgbdToCloud(const RgbdFrame& f) {
  const CameraIntrinsics& k = f.intrinsics;
  if (f.color.type() != CV_8UC3 || f.depth.type() != CV_16UC1 || f.color.size() != f.depth.size() ||
      k.width != f.color.cols || k.height != f.color.rows)
    throw Error(f.source + ": RGB-D frame needs a BGR colour and a 16-bit depth image of the intrinsics' size");
  PointCloud c;
  c.source = f.source;
  c.width = static_cast<std::uint32_t>(k.width);
  c.height = static_cast<std::uint32_t>(k.height);
  const std::size_t n = static_cast<std::size_t>(k.width) * k.height;
  c.points.resize(n);
  c.rgb.resize(n);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float invFx = static_cast<float>(1.0 / k.fx), invFy = static_cast<float>(1.0 / k.fy);
  const float cx = static_cast<float>(k.cx), cy = static_cast<float>(k.cy), unit = static_cast<float>(k.depthUnitM);
  for (int v = 0; v < k.height; ++v) {
    const auto* d = f.depth.ptr<std::uint16_t>(v);
    const auto* bgr = f.color.ptr<cv::Vec3b>(v);
    const float yr = (static_cast<float>(v) - cy) * invFy;
    Eigen::Vector3f* out = c.points.data() + static_cast<std::size_t>(v) * k.width;
    std::uint32_t* rgb = c.rgb.data() + static_cast<std::size_t>(v) * k.width;
    for (int u = 0; u < k.width; ++u) {
      const float z = static_cast<float>(d[u]) * unit;
      out[u] = d[u] ? Eigen::Vector3f((static_cast<float>(u) - cx) * invFx * z, yr * z, z)
                    : Eigen::Vector3f(nan, nan, nan);
      rgb[u] = (static_cast<std::uint32_t>(bgr[u][2]) << 16) | (static_cast<std::uint32_t>(bgr[u][1]) << 8) | bgr[u][0];
    }
  }
  return c;
}

std::optional<CameraIntrinsics> estimateIntrinsics(const PointCloud& cloud, double maxResidualPx) {
  if (!cloud.isOrganized() || cloud.width < 2) return std::nullopt;
  // Normal equations of u = fx * a + cx (a = x/z) and v = fy * b + cy.
  double sa = 0, saa = 0, su = 0, sau = 0, sb = 0, sbb = 0, sv = 0, sbv = 0, n = 0;
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const Eigen::Vector3f& p = cloud.points[i];
    if (!p.allFinite() || p.z() <= 0) continue;
    const double a = p.x() / p.z(), b = p.y() / p.z();
    const double u = static_cast<double>(i % cloud.width), v = static_cast<double>(i / cloud.width);
    sa += a, saa += a * a, su += u, sau += a * u, sb += b, sbb += b * b, sv += v, sbv += b * v, n += 1;
  }
  if (n < 100) return std::nullopt;
  const double da = n * saa - sa * sa, db = n * sbb - sb * sb;
  if (da <= 0 || db <= 0) return std::nullopt;
  CameraIntrinsics k;
  k.fx = (n * sau - sa * su) / da;
  k.cx = (su - k.fx * sa) / n;
  k.fy = (n * sbv - sb * sv) / db;
  k.cy = (sv - k.fy * sb) / n;
  k.width = static_cast<int>(cloud.width);
  k.height = static_cast<int>(cloud.height);
  if (!(k.fx > 0) || !(k.fy > 0)) return std::nullopt;
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const Eigen::Vector3f& p = cloud.points[i];
    if (!p.allFinite() || p.z() <= 0) continue;
    const double du = k.fx * p.x() / p.z() + k.cx - static_cast<double>(i % cloud.width);
    const double dv = k.fy * p.y() / p.z() + k.cy - static_cast<double>(i / cloud.width);
    if (std::fabs(du) > maxResidualPx || std::fabs(dv) > maxResidualPx) return std::nullopt;
  }
  return k;
}

RgbdPaths requireRgbdCompanions(const std::string& colorPath, const std::string& depth,
                                const std::string& intrinsics) {
  const RgbdPaths found = findRgbdCompanions(colorPath);
  RgbdPaths out{colorPath, depth.empty() ? found.depth : depth, intrinsics.empty() ? found.intrinsics : intrinsics};
  if (out.depth.empty())
    throw IoError(colorPath, "no depth image: give --depth, or put STEM_D_depth_u16.png (for STEM_C.png), "
                             "STEM_depth.png or STEM_depth.tiff beside it");
  if (out.intrinsics.empty())
    throw IoError(colorPath, "no intrinsics: give --intrinsics, or put STEM.intrinsics.json or intrinsics.json beside it");
  return out;
}

RgbdFrame readRgbdFrameBeside(const std::string& colorPath) {
  const RgbdPaths p = requireRgbdCompanions(colorPath);
  return readRgbdFrame(colorPath, p.depth, p.intrinsics);
}

}  // namespace orchard
