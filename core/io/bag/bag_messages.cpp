#include "io/bag/bag_messages.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "framework/errors.h"

namespace orchard::bag {
namespace {

enum : std::uint8_t { INT8 = 1, UINT8, INT16, UINT16, INT32, UINT32, FLOAT32, FLOAT64 };

std::size_t sizeOf(std::uint8_t datatype) {
  switch (datatype) {
    case INT8: case UINT8: return 1;
    case INT16: case UINT16: return 2;
    case INT32: case UINT32: case FLOAT32: return 4;
    case FLOAT64: return 8;
    default: return 0;
  }
}

const PointField* findField(const PointCloud2Msg& m, std::initializer_list<const char*> names) {
  for (const char* n : names)
    for (const PointField& f : m.fields)
      if (f.name == n) return &f;
  return nullptr;
}

// One field of one point as a double, byte order swapped when the cloud's
// differs from this machine's (little endian).
double fieldValue(const std::uint8_t* p, const PointField& f, bool swap) {
  std::uint8_t raw[8];
  const std::size_t n = sizeOf(f.datatype);
  std::memcpy(raw, p + f.offset, n);
  if (swap)
    for (std::size_t i = 0; i < n / 2; ++i) std::swap(raw[i], raw[n - 1 - i]);
  switch (f.datatype) {
    case INT8: { std::int8_t v; std::memcpy(&v, raw, 1); return v; }
    case UINT8: return raw[0];
    case INT16: { std::int16_t v; std::memcpy(&v, raw, 2); return v; }
    case UINT16: { std::uint16_t v; std::memcpy(&v, raw, 2); return v; }
    case INT32: { std::int32_t v; std::memcpy(&v, raw, 4); return v; }
    case UINT32: { std::uint32_t v; std::memcpy(&v, raw, 4); return v; }
    case FLOAT32: { float v; std::memcpy(&v, raw, 4); return v; }
    default: { double v; std::memcpy(&v, raw, 8); return v; }
  }
}

void checkField(const PointCloud2Msg& m, const PointField& f, const std::string& where) {
  const std::size_t n = sizeOf(f.datatype);
  if (n == 0) throw IoError(where, "PointCloud2 field " + f.name + " has datatype " + std::to_string(f.datatype) +
                                       " (not 1-8)");
  if (f.offset + n > m.pointStep)
    throw IoError(where, "PointCloud2 field " + f.name + " at offset " + std::to_string(f.offset) +
                             " lies beyond the point step " + std::to_string(m.pointStep));
}

}  // namespace

MsgKind kindOfType(const std::string& type) {
  const std::string t = type.rfind("sensor_msgs/msg/", 0) == 0 ? "sensor_msgs/" + type.substr(16) : type;
  if (t == "sensor_msgs/PointCloud2") return MsgKind::PointCloud2;
  if (t == "sensor_msgs/Image") return MsgKind::Image;
  if (t == "sensor_msgs/CompressedImage") return MsgKind::CompressedImage;
  if (t == "sensor_msgs/CameraInfo") return MsgKind::CameraInfo;
  return MsgKind::Other;
}

PointCloud toCloud(const PointCloud2Msg& m, const std::string& where) {
  const PointField* x = findField(m, {"x"});
  const PointField* y = findField(m, {"y"});
  const PointField* z = findField(m, {"z"});
  if (!x || !y || !z) throw IoError(where, "PointCloud2 without x, y and z fields");
  const PointField* rgb = findField(m, {"rgb", "rgba"});
  const PointField* intensity = findField(m, {"intensity", "i"});
  for (const PointField* f : {x, y, z, rgb, intensity})
    if (f) checkField(m, *f, where);
  if (rgb && sizeOf(rgb->datatype) != 4) rgb = nullptr;  // packed colour is 4 bytes; anything else is not colour
  const std::uint64_t n = static_cast<std::uint64_t>(m.width) * m.height;
  if (m.pointStep == 0 || m.rowStep < static_cast<std::uint64_t>(m.width) * m.pointStep ||
      static_cast<std::uint64_t>(m.rowStep) * m.height > m.data.size())
    throw IoError(where, "PointCloud2 of " + std::to_string(m.width) + " x " + std::to_string(m.height) +
                             " points (step " + std::to_string(m.pointStep) + ", row " + std::to_string(m.rowStep) +
                             ") does not fit its " + std::to_string(m.data.size()) + " bytes");
  const bool swap = m.bigEndian;  // this build runs on little-endian machines
  PointCloud c;
  c.source = where;
  // No points (a scan that saw nothing is published so): an empty cloud,
  // without walking the rows -- a width of 0 lets any height fit the data
  // (fuzz find: 4 billion empty rows).
  if (n == 0) return c;
  c.points.resize(n);
  if (rgb) c.rgb.resize(n);
  if (intensity) c.intensity.resize(n);
  for (std::uint32_t row = 0; row < m.height; ++row)
    for (std::uint32_t col = 0; col < m.width; ++col) {
      const std::uint8_t* p = m.data.data() + static_cast<std::size_t>(row) * m.rowStep +
                              static_cast<std::size_t>(col) * m.pointStep;
      const std::size_t i = static_cast<std::size_t>(row) * m.width + col;
      c.points[i] = {static_cast<float>(fieldValue(p, *x, swap)), static_cast<float>(fieldValue(p, *y, swap)),
                     static_cast<float>(fieldValue(p, *z, swap))};
      if (rgb) {
        std::uint32_t packed;
        std::memcpy(&packed, p + rgb->offset, 4);
        if (swap) packed = __builtin_bswap32(packed);
        c.rgb[i] = packed & 0xFFFFFFu;
      }
      if (intensity) c.intensity[i] = static_cast<float>(fieldValue(p, *intensity, swap));
    }
  c.width = m.width;
  c.height = m.height;
  if (m.height <= 1) c.setUnorganized();
  c.source = where;
  return c;
}

namespace {

cv::Mat imageData(const ImageMsg& m, int type, const std::string& where) {
  const std::size_t pixel = CV_ELEM_SIZE(type);
  if (m.width == 0 || m.height == 0) throw IoError(where, "an empty image (" + m.encoding + ")");
  constexpr std::uint32_t kMaxSide = 1u << 20;  // cv::Mat sizes are int; no camera comes near
  if (m.width > kMaxSide || m.height > kMaxSide)
    throw IoError(where, "a " + std::to_string(m.width) + " x " + std::to_string(m.height) + " image (over " +
                             std::to_string(kMaxSide) + " px a side)");
  // A row must start on a whole channel value (cv::Mat refuses others; fuzz find).
  if (m.step % CV_ELEM_SIZE1(type) != 0)
    throw IoError(where, "a " + m.encoding + " image whose row step " + std::to_string(m.step) +
                             " is not a whole number of " + std::to_string(CV_ELEM_SIZE1(type)) + "-byte values");
  if (m.step < m.width * pixel || static_cast<std::uint64_t>(m.step) * m.height > m.data.size())
    throw IoError(where, "a " + std::to_string(m.width) + " x " + std::to_string(m.height) + " " + m.encoding +
                             " image (step " + std::to_string(m.step) + ") does not fit its " +
                             std::to_string(m.data.size()) + " bytes");
  cv::Mat view(static_cast<int>(m.height), static_cast<int>(m.width), type, const_cast<std::uint8_t*>(m.data.data()),
               m.step);
  cv::Mat out = view.clone();
  if (m.bigEndian && CV_ELEM_SIZE1(type) > 1) {
    cv::Mat bytes = out.reshape(1, static_cast<int>(out.total() * out.channels()));
    for (int i = 0; i < bytes.rows; ++i) {
      std::uint8_t* p = bytes.ptr<std::uint8_t>(i);
      std::reverse(p, p + CV_ELEM_SIZE1(type));
    }
  }
  return out;
}

}  // namespace

cv::Mat toColorImage(const ImageMsg& m, const std::string& where) {
  cv::Mat out;
  if (m.encoding == "bgr8") return imageData(m, CV_8UC3, where);
  if (m.encoding == "rgb8") cv::cvtColor(imageData(m, CV_8UC3, where), out, cv::COLOR_RGB2BGR);
  else if (m.encoding == "bgra8") cv::cvtColor(imageData(m, CV_8UC4, where), out, cv::COLOR_BGRA2BGR);
  else if (m.encoding == "rgba8") cv::cvtColor(imageData(m, CV_8UC4, where), out, cv::COLOR_RGBA2BGR);
  else if (m.encoding == "mono8" || m.encoding == "8UC1") cv::cvtColor(imageData(m, CV_8UC1, where), out, cv::COLOR_GRAY2BGR);
  else throw IoError(where, "a colour image in encoding '" + m.encoding + "' (read: rgb8, bgr8, rgba8, bgra8, mono8)");
  return out;
}

cv::Mat toDepthImage(const ImageMsg& m, const std::string& where) {
  if (m.encoding == "16UC1" || m.encoding == "mono16") return imageData(m, CV_16UC1, where);  // mm (REP 118)
  if (m.encoding == "32FC1") {  // metres (REP 118); NaN and 0 are no depth
    const cv::Mat metres = imageData(m, CV_32FC1, where);
    cv::Mat mm(metres.size(), CV_16UC1);
    for (int r = 0; r < metres.rows; ++r)
      for (int c = 0; c < metres.cols; ++c) {
        const float v = metres.at<float>(r, c);
        mm.at<std::uint16_t>(r, c) =
            std::isfinite(v) && v > 0 ? static_cast<std::uint16_t>(std::min(65535.0f, std::round(v * 1000))) : 0;
      }
    return mm;
  }
  throw IoError(where, "a depth image in encoding '" + m.encoding + "' (read: 16UC1 and mono16 in mm, 32FC1 in m)");
}

cv::Mat toColorImage(const CompressedImageMsg& m, const std::string& where) {
  if (m.data.empty()) throw IoError(where, "an empty compressed image");
  cv::Mat out = cv::imdecode(m.data, cv::IMREAD_COLOR);
  if (out.empty()) throw IoError(where, "a compressed image ('" + m.format + "') that does not decode");
  return out;
}

cv::Mat toDepthImage(const CompressedImageMsg& m, const std::string& where) {
  // compressed_depth_image_transport prefixes a 12-byte configuration header
  // to its PNG ("16UC1; compressedDepth png"); a plain PNG has none.
  std::vector<std::uint8_t> png = m.data;
  if (m.format.find("compressedDepth") != std::string::npos && png.size() > 12) png.erase(png.begin(), png.begin() + 12);
  cv::Mat out = png.empty() ? cv::Mat() : cv::imdecode(png, cv::IMREAD_ANYDEPTH);
  if (out.empty()) throw IoError(where, "a compressed depth image ('" + m.format + "') that does not decode");
  if (out.type() != CV_16UC1) throw IoError(where, "a compressed depth image that is not 16-bit ('" + m.format + "')");
  return out;
}

CameraIntrinsics toIntrinsics(const CameraInfoMsg& m, const std::string& where) {
  if (!(m.k[0] > 0) || !(m.k[4] > 0))
    throw IoError(where, "CameraInfo without a camera matrix K (the camera is not calibrated)");
  CameraIntrinsics k;
  k.fx = m.k[0], k.fy = m.k[4], k.cx = m.k[2], k.cy = m.k[5];
  k.width = static_cast<int>(m.width), k.height = static_cast<int>(m.height);
  k.depthUnitM = 0.001;
  return k;
}

}  // namespace orchard::bag
