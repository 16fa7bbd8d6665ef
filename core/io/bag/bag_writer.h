#pragma once
// Writing robot recordings, for tests that need bags of their own and for
// turning frames into a recording: a ROS 1 bag through rosbag_storage (none,
// bz2 or lz4 chunks), a ROS 2 bag as rosbag2's sqlite3 storage (a folder with
// metadata.yaml and one .db3, CDR messages). Both write to a temporary name
// and rename, so a crash leaves no half bag under the real name.
#include <cstdint>
#include <string>
#include <variant>
#include <vector>

#include "io/bag/bag_messages.h"

namespace orchard::bag {

struct OutMessage {
  std::string topic;
  std::int64_t recordNs = 0;  // when the recorder received it
  std::variant<PointCloud2Msg, ImageMsg, CompressedImageMsg, CameraInfoMsg> msg;
};

void writeRos1Bag(const std::string& path, const std::vector<OutMessage>& messages,
                  const std::string& compression = "lz4");
void writeRos2Bag(const std::string& folder, const std::vector<OutMessage>& messages);

// Messages of OrchardLab's data, as a driver would publish them.
// x, y, z FLOAT32 (and rgb packed in a FLOAT32, intensity) at 16 or 32 bytes
// a point; organized clouds keep their grid.
PointCloud2Msg cloudMessage(const PointCloud& cloud, std::int64_t stampNs, const std::string& frame);
ImageMsg colorMessage(const cv::Mat& bgr, std::int64_t stampNs, const std::string& frame);   // rgb8
ImageMsg depthMessage(const cv::Mat& depth16, std::int64_t stampNs, const std::string& frame);  // 16UC1, mm
CameraInfoMsg cameraInfoMessage(const CameraIntrinsics& k, std::int64_t stampNs, const std::string& frame,
                                double baselineM = 0);  // the right camera of a rig: P[3] = -f * baseline

}  // namespace orchard::bag
