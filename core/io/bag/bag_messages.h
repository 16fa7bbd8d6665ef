#pragma once
// The sensor_msgs messages a robot recording brings, as plain structures that
// both bag formats decode into (ROS 1 through Debian's message libraries,
// ROS 2 from CDR), and their conversion to OrchardLab's inputs. Every decoder
// checks sizes against the bytes it has: a cut or corrupt message is an
// IoError naming the bag, topic and stamp, never a read past the end.
#include <array>
#include <cstdint>
#include <opencv2/core/mat.hpp>
#include <string>
#include <vector>

#include "framework/cloud.h"
#include "rgbd/rgbd_frame.h"

namespace orchard::bag {

struct MsgHeader {
  std::int64_t stampNs = 0;  // header.stamp, ns since the epoch
  std::string frameId;
};

struct PointField {
  std::string name;
  std::uint32_t offset = 0;
  std::uint8_t datatype = 0;  // 1 INT8 .. 8 FLOAT64 (sensor_msgs/PointField)
  std::uint32_t count = 1;
};

struct PointCloud2Msg {
  MsgHeader header;
  std::uint32_t height = 0, width = 0;
  std::vector<PointField> fields;
  bool bigEndian = false;
  std::uint32_t pointStep = 0, rowStep = 0;
  std::vector<std::uint8_t> data;
  bool dense = false;
};

struct ImageMsg {
  MsgHeader header;
  std::uint32_t height = 0, width = 0;
  std::string encoding;  // rgb8, bgr8, mono8, mono16, 16UC1, 32FC1, rgba8, bgra8
  bool bigEndian = false;
  std::uint32_t step = 0;
  std::vector<std::uint8_t> data;
};

struct CompressedImageMsg {
  MsgHeader header;
  std::string format;  // "jpeg", "png", "16UC1; compressedDepth png" ...
  std::vector<std::uint8_t> data;
};

struct CameraInfoMsg {
  MsgHeader header;
  std::uint32_t height = 0, width = 0;
  std::string distortionModel;
  std::vector<double> d;
  std::array<double, 9> k{}, r{};
  std::array<double, 12> p{};
};

// The message types OrchardLab reads, by their ROS 1 and ROS 2 names.
enum class MsgKind { PointCloud2, Image, CompressedImage, CameraInfo, Other };
MsgKind kindOfType(const std::string& type);  // "sensor_msgs/PointCloud2", "sensor_msgs/msg/PointCloud2"

// x, y, z (FLOAT32 or FLOAT64) and, when present, rgb/rgba (packed in a
// FLOAT32 or UINT32) and intensity; organized when height > 1. IoError(where)
// when x, y or z is missing or the sizes do not fit the data.
PointCloud toCloud(const PointCloud2Msg& msg, const std::string& where);
// A colour image as BGR 8-bit; a depth image as 16-bit counts with the unit
// (16UC1/mono16: mm; 32FC1: m, stored as mm). IoError(where) for another
// encoding or a size that does not fit.
cv::Mat toColorImage(const ImageMsg& msg, const std::string& where);
cv::Mat toDepthImage(const ImageMsg& msg, const std::string& where);
cv::Mat toColorImage(const CompressedImageMsg& msg, const std::string& where);
cv::Mat toDepthImage(const CompressedImageMsg& msg, const std::string& where);
// K's fx, fy, cx, cy and the size; IoError(where) when K is empty (camera not calibrated).
CameraIntrinsics toIntrinsics(const CameraInfoMsg& msg, const std::string& where);

}  // namespace orchard::bag
