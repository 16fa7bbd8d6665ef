#include "io/bag/bag_writer.h"

#include <sqlite3.h>

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <map>
#include <set>

#include "framework/atomic_file.h"
#include "framework/errors.h"
#include "io/bag/cdr.h"

namespace orchard::bag {
namespace fs = std::filesystem;

namespace {

std::string ros2Type(const OutMessage& m) {
  switch (m.msg.index()) {
    case 0: return "sensor_msgs/msg/PointCloud2";
    case 1: return "sensor_msgs/msg/Image";
    case 2: return "sensor_msgs/msg/CompressedImage";
    default: return "sensor_msgs/msg/CameraInfo";
  }
}

void check(int rc, sqlite3* db, const std::string& path) {
  if (rc != SQLITE_OK && rc != SQLITE_DONE && rc != SQLITE_ROW)
    throw IoError(path, std::string("cannot write the bag database: ") + sqlite3_errmsg(db));
}

}  // namespace

void writeRos2Bag(const std::string& folder, const std::vector<OutMessage>& messages) {
  const fs::path final(folder), tmp = fs::path(folder + ".orchardlab-tmp");
  std::error_code ec;
  fs::remove_all(tmp, ec);
  fs::create_directories(tmp, ec);
  if (ec) throw IoError(folder, "cannot create the bag folder: " + ec.message());
  const std::string name = final.filename().string() + "_0.db3";
  const std::string dbPath = (tmp / name).string();
  sqlite3* db = nullptr;
  if (sqlite3_open(dbPath.c_str(), &db) != SQLITE_OK) throw IoError(dbPath, "cannot create the bag database");
  struct Closer {
    sqlite3* db;
    ~Closer() { sqlite3_close(db); }
  } closer{db};
  check(sqlite3_exec(db,
                     "CREATE TABLE schema(schema_version INTEGER PRIMARY KEY, ros_distro TEXT NOT NULL);"
                     "INSERT INTO schema VALUES (3, 'humble');"
                     "CREATE TABLE metadata(id INTEGER PRIMARY KEY, metadata_version INTEGER NOT NULL, metadata TEXT NOT NULL);"
                     "CREATE TABLE topics(id INTEGER PRIMARY KEY, name TEXT NOT NULL, type TEXT NOT NULL, "
                     "serialization_format TEXT NOT NULL, offered_qos_profiles TEXT NOT NULL);"
                     "CREATE TABLE messages(id INTEGER PRIMARY KEY, topic_id INTEGER NOT NULL, timestamp INTEGER NOT NULL, "
                     "data BLOB NOT NULL);"
                     "CREATE INDEX timestamp_idx ON messages (timestamp ASC);"
                     "BEGIN;",
                     nullptr, nullptr, nullptr),
        db, dbPath);
  std::map<std::string, int> topicIds;
  std::map<std::string, std::size_t> counts;
  std::int64_t first = 0, last = 0;
  bool any = false;
  sqlite3_stmt* topic = nullptr;
  sqlite3_stmt* message = nullptr;
  sqlite3_prepare_v2(db, "INSERT INTO topics VALUES (?, ?, ?, 'cdr', '')", -1, &topic, nullptr);
  sqlite3_prepare_v2(db, "INSERT INTO messages (topic_id, timestamp, data) VALUES (?, ?, ?)", -1, &message, nullptr);
  for (const OutMessage& m : messages) {
    auto [it, added] = topicIds.emplace(m.topic, static_cast<int>(topicIds.size() + 1));
    if (added) {
      const std::string type = ros2Type(m);
      sqlite3_bind_int(topic, 1, it->second);
      sqlite3_bind_text(topic, 2, m.topic.c_str(), -1, SQLITE_TRANSIENT);
      sqlite3_bind_text(topic, 3, type.c_str(), -1, SQLITE_TRANSIENT);
      check(sqlite3_step(topic), db, dbPath);
      sqlite3_reset(topic);
    }
    const std::vector<std::uint8_t> data = std::visit([](const auto& msg) { return encodeCdr(msg); }, m.msg);
    sqlite3_bind_int(message, 1, it->second);
    sqlite3_bind_int64(message, 2, m.recordNs);
    sqlite3_bind_blob(message, 3, data.data(), static_cast<int>(data.size()), SQLITE_TRANSIENT);
    check(sqlite3_step(message), db, dbPath);
    sqlite3_reset(message);
    ++counts[m.topic];
    first = any ? std::min(first, m.recordNs) : m.recordNs;
    last = any ? std::max(last, m.recordNs) : m.recordNs;
    any = true;
  }
  sqlite3_finalize(topic);
  sqlite3_finalize(message);
  check(sqlite3_exec(db, "COMMIT;", nullptr, nullptr, nullptr), db, dbPath);

  std::string yaml = "rosbag2_bagfile_information:\n  version: 5\n  storage_identifier: sqlite3\n";
  yaml += "  duration:\n    nanoseconds: " + std::to_string(last - first) + "\n";
  yaml += "  starting_time:\n    nanoseconds_since_epoch: " + std::to_string(first) + "\n";
  yaml += "  message_count: " + std::to_string(messages.size()) + "\n  topics_with_message_count:\n";
  for (const auto& [name, id] : topicIds) {
    const auto m = std::find_if(messages.begin(), messages.end(), [&n = name](const OutMessage& o) { return o.topic == n; });
    yaml += "    - topic_metadata:\n        name: " + name + "\n        type: " + ros2Type(*m) +
            "\n        serialization_format: cdr\n        offered_qos_profiles: \"\"\n      message_count: " +
            std::to_string(counts[name]) + "\n";
  }
  yaml += "  compression_format: \"\"\n  compression_mode: \"\"\n  relative_file_paths:\n    - " + name + "\n";
  writeFileAtomically((tmp / "metadata.yaml").string(), yaml);
  sqlite3_close(db);
  closer.db = nullptr;
  fs::remove_all(final, ec);
  fs::rename(tmp, final, ec);
  if (ec) throw IoError(folder, "cannot move the bag into place: " + ec.message());
}

PointCloud2Msg cloudMessage(const PointCloud& c, std::int64_t stampNs, const std::string& frame) {
  PointCloud2Msg m;
  m.header = {stampNs, frame};
  m.width = c.isOrganized() ? c.width : static_cast<std::uint32_t>(c.size());
  m.height = c.isOrganized() ? c.height : 1;
  std::uint32_t offset = 0;
  for (const char* n : {"x", "y", "z"}) m.fields.push_back({n, offset, 7, 1}), offset += 4;
  if (c.hasColor()) m.fields.push_back({"rgb", offset, 7, 1}), offset += 4;
  if (c.hasIntensity()) m.fields.push_back({"intensity", offset, 7, 1}), offset += 4;
  m.pointStep = offset <= 16 ? 16 : 32;  // padded, as PCL's point types are
  m.rowStep = m.pointStep * m.width;
  m.data.assign(static_cast<std::size_t>(m.rowStep) * m.height, 0);
  bool dense = true;
  for (std::size_t i = 0; i < c.size(); ++i) {
    std::uint8_t* p = m.data.data() + i * m.pointStep;
    std::memcpy(p, c.points[i].data(), 12);
    dense = dense && c.points[i].allFinite();
    std::uint32_t o = 12;
    if (c.hasColor()) std::memcpy(p + o, &c.rgb[i], 4), o += 4;
    if (c.hasIntensity()) std::memcpy(p + o, &c.intensity[i], 4);
  }
  m.dense = dense;
  return m;
}

ImageMsg colorMessage(const cv::Mat& bgr, std::int64_t stampNs, const std::string& frame) {
  ImageMsg m;
  m.header = {stampNs, frame};
  m.height = static_cast<std::uint32_t>(bgr.rows), m.width = static_cast<std::uint32_t>(bgr.cols);
  m.encoding = "rgb8";
  m.step = m.width * 3;
  m.data.resize(static_cast<std::size_t>(m.step) * m.height);
  for (int r = 0; r < bgr.rows; ++r)
    for (int c = 0; c < bgr.cols; ++c) {
      const cv::Vec3b v = bgr.at<cv::Vec3b>(r, c);
      std::uint8_t* p = m.data.data() + static_cast<std::size_t>(r) * m.step + static_cast<std::size_t>(c) * 3;
      p[0] = v[2], p[1] = v[1], p[2] = v[0];
    }
  return m;
}

ImageMsg depthMessage(const cv::Mat& depth16, std::int64_t stampNs, const std::string& frame) {
  ImageMsg m;
  m.header = {stampNs, frame};
  m.height = static_cast<std::uint32_t>(depth16.rows), m.width = static_cast<std::uint32_t>(depth16.cols);
  m.encoding = "16UC1";
  m.step = m.width * 2;
  m.data.resize(static_cast<std::size_t>(m.step) * m.height);
  for (int r = 0; r < depth16.rows; ++r) std::memcpy(m.data.data() + static_cast<std::size_t>(r) * m.step, depth16.ptr(r), m.step);
  return m;
}

CameraInfoMsg cameraInfoMessage(const CameraIntrinsics& k, std::int64_t stampNs, const std::string& frame,
                                double baselineM) {
  CameraInfoMsg m;
  m.header = {stampNs, frame};
  m.width = static_cast<std::uint32_t>(k.width), m.height = static_cast<std::uint32_t>(k.height);
  m.distortionModel = "plumb_bob";
  m.d = {0, 0, 0, 0, 0};
  m.k = {k.fx, 0, k.cx, 0, k.fy, k.cy, 0, 0, 1};
  m.r = {1, 0, 0, 0, 1, 0, 0, 0, 1};
  m.p = {k.fx, 0, k.cx, -k.fx * baselineM, 0, k.fy, k.cy, 0, 0, 0, 1, 0};
  return m;
}

}  // namespace orchard::bag
