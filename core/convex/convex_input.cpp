#include "convex/convex_input.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "apples/grap_truth.h"
#include "convex/fruit_scenes.h"
#include "framework/atomic_file.h"
#include "framework/errors.h"
#include "framework/image_file.h"
#include "framework/json_fields.h"
#include "io/bag/bag_frames.h"
#include "io/cloud_io.h"
#include "rgbd/rgbd_io.h"

namespace orchard::convex {
namespace fs = std::filesystem;

namespace {

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}
bool endsWith(const std::string& s, const std::string& suffix) {
  return s.size() > suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}
std::string firstExisting(const fs::path& dir, std::initializer_list<std::string> names) {
  for (const auto& n : names) {
    std::error_code ec;
    if (fs::is_regular_file(dir / n, ec)) return (dir / n).string();
  }
  return {};
}

// STEM_depth -> STEM, STEM_D_depth_u16 -> STEM (GRAP), else the stem itself.
std::string baseStem(const std::string& stem) {
  for (const char* suffix : {"_D_depth_u16", "_depth"})
    if (endsWith(stem, suffix)) return stem.substr(0, stem.size() - std::string(suffix).size());
  return stem;
}

ConvexFiles depthCompanions(const std::string& depthPath) {
  const fs::path p(depthPath), dir = p.parent_path();
  const std::string stem = p.stem().string(), base = baseStem(stem);
  ConvexFiles f;
  f.depth = depthPath;
  f.intrinsics = firstExisting(dir, {stem + ".intrinsics.json", stem + ".intrinsics.yaml", stem + ".intrinsics.yml",
                                     stem + ".intrinsics.xml", base + ".intrinsics.json", base + ".xml",
                                     "intrinsics.json", "intrinsics.yaml", "intrinsics.yml", "intrinsics.xml"});
  f.color = firstExisting(dir, {base + "_C.png", base + "_rgb.png", base + "_rgb.tiff", base + "_rgb.tif"});
  f.labels = firstExisting(dir, {stem + ".labels.png", base + ".labels.png", base + "_labels.png"});
  return f;
}

// The depth in metres: a 16-bit (or 8-bit) image in the intrinsics' depth
// unit, or a 32/64-bit float image already in metres (ROS REP 118's 32FC1,
// as Open3D and most converters write it; NaN and infinities: no depth).
cv::Mat depthMetres(const std::string& path, double unit) {
  cv::Mat raw;
  try {
    // A recording's depth comes as counts in mm (bag::toDepthImage), below.
    if (!bag::isBagFrameRef(path)) raw = readImageFile(path, cv::IMREAD_UNCHANGED | cv::IMREAD_ANYDEPTH);
  } catch (const cv::Exception&) {
    raw.release();
  }
  cv::Mat z;
  if (!raw.empty() && raw.channels() == 1 && (raw.depth() == CV_32F || raw.depth() == CV_64F)) {
    raw.convertTo(z, CV_32F);
    cv::patchNaNs(z, 0);
    z.setTo(0, (z == std::numeric_limits<float>::infinity()) | (z < 0));
    return z;
  }
  readDepthImage(path).convertTo(z, CV_32F, unit);  // names the file when it is no depth image
  return z;
}

// The GRAP fruit mask cut by the boxes (see the header).
ObjectLabels grapLabels(const std::string& colorPath, const cv::Size& size, std::vector<std::string>* filesRead) {
  const apples::GrapTruthFiles files = apples::findGrapTruthFiles(colorPath);
  if (!files.complete() || files.mask.empty()) return {};
  const AppleTruthList truth = apples::loadGrapTruth(files, nullptr);
  const cv::Mat mask = readImageFile(files.mask, cv::IMREAD_GRAYSCALE);
  if (mask.empty()) throw IoError(files.mask, "cannot read the fruit mask");
  if (mask.size() != size) throw IoError(files.mask, "the fruit mask is not the depth image's size");
  if (filesRead) filesRead->insert(filesRead->end(), {files.annotations, files.labelmap, files.mask});
  ObjectLabels labels;
  labels.ids = cv::Mat(size, CV_32S, cv::Scalar(0));
  for (std::size_t i = 0; i < truth.size(); ++i)
    labels.objects[static_cast<int>(i) + 1] = {true, truth[i].kind == "ball" ? "ball" : "apple"};
  for (int v = 0; v < size.height; ++v)
    for (int u = 0; u < size.width; ++u) {
      if (!mask.at<uchar>(v, u)) continue;
      double best = INFINITY;
      for (std::size_t i = 0; i < truth.size(); ++i) {
        if (!truth[i].box || !truth[i].box->contains(u, v)) continue;
        const ImageBox& b = *truth[i].box;
        const double d = std::hypot(u - 0.5 * (b.u0 + b.u1), v - 0.5 * (b.v0 + b.v1));
        if (d < best) best = d, labels.ids.at<int>(v, u) = static_cast<int>(i) + 1;
      }
    }
  return labels;
}

}  // namespace

bool convexAcceptsPath(const std::string& path) {
  const std::string ext = lower(fs::path(path).extension().string());
  return isImagePath(path) || ext == ".pcd" || ext == ".ply";
}

bool isDepthImageName(const std::string& path) {
  if (!isImagePath(path)) return false;
  const std::string stem = lower(fs::path(path).stem().string());
  return stem == "depth" || endsWith(stem, "_depth") || endsWith(stem, "_d_depth_u16") || endsWith(stem, ".depth");
}

ObjectLabels loadObjectLabels(const std::string& labelsPath, const cv::Size& expected) {
  const cv::Mat raw = readImageFile(labelsPath, cv::IMREAD_UNCHANGED);
  if (raw.empty()) throw IoError(labelsPath, "cannot read the label image");
  if (raw.channels() != 1) throw IoError(labelsPath, "a label image has one channel (object id per pixel)");
  if (raw.size() != expected)
    throw IoError(labelsPath, "the label image is " + std::to_string(raw.cols) + "x" + std::to_string(raw.rows) +
                                  ", the depth image " + std::to_string(expected.width) + "x" +
                                  std::to_string(expected.height));
  ObjectLabels labels;
  raw.convertTo(labels.ids, CV_32S);
  const std::string objectsPath = objectsPathFor(labelsPath);
  if (!std::filesystem::exists(objectsPath))
    throw IoError(objectsPath, "missing: the label image's objects (id, kind, shape)");
  const std::string text = readFile(objectsPath);
  try {
    const nlohmann::json objects = parseJsonStrict(text, objectsPath);
    if (!objects.is_array()) throw IoError(objectsPath, "expected an array of objects");
    for (const auto& o : objects) {
      // A 16-bit label image holds ids 0..65535; get<int>() of 1e30 would be
      // undefined behaviour (float-to-int overflow).
      const nlohmann::json& idValue = o.at("id");
      const double idNumber = idValue.is_number() ? idValue.get<double>() : -1;
      if (!(idNumber >= 0 && idNumber <= 65535 && idNumber == std::floor(idNumber)))
        throw IoError(objectsPath, "an object's id must be a whole number in 0..65535 (got " + idValue.dump() + ")");
      const int id = static_cast<int>(idNumber);
      const std::string kind = o.at("kind").get<std::string>();
      labels.objects[id] = {kind == "fruit", o.value("shape", kind)};
    }
  } catch (const nlohmann::json::exception& e) {
    throw IoError(objectsPath, std::string("malformed objects JSON: ") + e.what());
  }
  return labels;
}

ConvexInput loadConvexInput(const std::string& frame, const std::string& intrinsics, const std::string& labels,
                            bool findLabels, std::vector<std::string>* filesRead) {
  std::error_code ec;
  // A recording's message: a PointCloud2 reads as a cloud, an image (or a
  // colour + depth pair) as a depth image with its CameraInfo.
  const bool recorded = bag::isBagFrameRef(frame);
  if (!recorded && !fs::is_regular_file(frame, ec)) throw IoError(frame, "no such file");
  ConvexInput in;
  in.name = frame;
  in.depth.source = frame;
  const std::string ext = lower(fs::path(recorded ? bag::frameStandIn(frame) : frame).extension().string());
  const auto read = [&](const std::string& f) {
    if (filesRead && !f.empty()) filesRead->push_back(f);
  };
  if (ext == ".pcd" || ext == ".ply") {
    const PointCloud cloud = loadCloud(frame);
    read(frame);
    const auto k = estimateIntrinsics(cloud);
    if (!k) throw IoError(frame, "not a depth image: the cloud is not organized by a pinhole camera");
    in.files.depth = frame;
    in.depth.k = *k;
    in.depth.z = cv::Mat(static_cast<int>(cloud.height), static_cast<int>(cloud.width), CV_32F, cv::Scalar(0));
    if (cloud.hasColor()) in.depth.color = cv::Mat(in.depth.z.size(), CV_8UC3);
    for (std::size_t i = 0; i < cloud.size(); ++i) {
      const int v = static_cast<int>(i / cloud.width), u = static_cast<int>(i % cloud.width);
      const float z = cloud.points[i].z();
      if (std::isfinite(z) && z > 0) in.depth.z.at<float>(v, u) = z;
      if (cloud.hasColor()) {
        const std::uint32_t c = cloud.rgb[i];
        in.depth.color.at<cv::Vec3b>(v, u) = {uchar(c & 255), uchar(c >> 8 & 255), uchar(c >> 16 & 255)};
      }
    }
  } else {
    cv::Mat probe = recorded ? cv::Mat() : readImageFile(frame, cv::IMREAD_UNCHANGED);
    if (!recorded && probe.empty()) throw IoError(frame, "cannot read the image");
    if (recorded) {
      in.files.depth = frame;  // readDepthImage takes the pair's depth message, or the only one
      in.files.intrinsics = frame;  // loadIntrinsics: the CameraInfo beside it
      if (!bag::pairedRef(frame).empty()) in.files.color = frame;
    } else if (probe.channels() == 1 && (probe.depth() != CV_8U || isDepthImageName(frame))) {
      in.files = depthCompanions(frame);
    } else {
      // A colour image: the depth beside it by the RGB-D naming rule.
      const RgbdPaths p = requireRgbdCompanions(frame);
      in.files = depthCompanions(p.depth);
      in.files.intrinsics = p.intrinsics, in.files.color = frame;
    }
    if (!intrinsics.empty()) in.files.intrinsics = intrinsics;
    if (in.files.intrinsics.empty())
      throw IoError(in.files.depth, "no intrinsics: give --intrinsics (JSON, OpenCV YAML or PCL grabber XML) or put "
                                    "STEM.intrinsics.json or intrinsics.json beside it");
    CameraIntrinsics k = loadIntrinsics(in.files.intrinsics);
    const cv::Mat z = depthMetres(in.files.depth, k.depthUnitM);
    const cv::Size raw = z.size();
    if (k.width == 0) k.width = raw.width, k.height = raw.height;  // the grabber XML has no size
    if (k.width != raw.width || k.height != raw.height)
      throw IoError(in.files.intrinsics, "intrinsics are for " + std::to_string(k.width) + "x" +
                                             std::to_string(k.height) + ", the depth image " + in.files.depth +
                                             " is " + std::to_string(raw.width) + "x" + std::to_string(raw.height));
    validateIntrinsics(k, in.files.intrinsics);
    in.depth.k = k;
    in.depth.z = z;
    read(in.files.depth);
    read(in.files.intrinsics);
    if (!in.files.color.empty()) {
      cv::Mat color = readColorImage(in.files.color);
      if (color.size() == raw) in.depth.color = color, read(in.files.color);
    }
  }
  if (!labels.empty()) in.files.labels = labels;
  if (!findLabels && labels.empty()) in.files.labels.clear();
  if (!in.files.labels.empty()) {
    in.labels = loadObjectLabels(in.files.labels, in.depth.z.size());
    in.files.objects = objectsPathFor(in.files.labels);
    in.labelsSource = "labels image " + in.files.labels;
    read(in.files.labels);
    read(in.files.objects);
  } else if (findLabels && !in.files.color.empty()) {
    in.labels = grapLabels(in.files.color, in.depth.z.size(), filesRead);
    if (!in.labels.empty()) in.labelsSource = "GRAP fruit mask and boxes";
  }
  return in;
}

}  // namespace orchard::convex
