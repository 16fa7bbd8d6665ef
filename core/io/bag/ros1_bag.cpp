// ROS 1 bags (format 2.0). A whole bag is read through Debian's
// rosbag_storage (its index, compressed chunks); a bag whose index is missing
// because the recording was cut short (rosbag_storage refuses those: it asks
// for `rosbag reindex`) is scanned record by record up to the damage, so the
// frames recorded before it stay usable. Messages are decoded by the
// sensor_msgs message libraries either way.
#include "io/bag/bag_reader.h"

#ifdef ORCHARD_HAVE_ROS1
#include <bzlib.h>
#include <roslz4/lz4s.h>
#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/CompressedImage.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/PointCloud2.h>

#include <cstring>
#include <fstream>
#include <map>
#endif

#include <filesystem>

#include "framework/errors.h"
#include "io/bag/bag_writer.h"

namespace orchard::bag {

#ifndef ORCHARD_HAVE_ROS1
namespace {
constexpr const char* kNoRos1 =
    "a ROS 1 bag, and this OrchardLab was built without ROS 1 support (install librosbag-storage-dev and "
    "libsensor-msgs-dev, then build again)";
}
std::unique_ptr<BagReader> openRos1Bag(const std::string& path) { throw IoError(path, kNoRos1); }
void writeRos1Bag(const std::string& path, const std::vector<OutMessage>&, const std::string&) {
  throw IoError(path, kNoRos1);
}
#else
namespace {

std::int64_t nanoseconds(const ros::Time& t) { return static_cast<std::int64_t>(t.sec) * 1000000000LL + t.nsec; }

MsgHeader header(const std_msgs::Header& h) { return {nanoseconds(h.stamp), h.frame_id}; }

// ROS 1 serialised message -> our structures, through the message library.
template <class RosMsg>
RosMsg deserialize(std::vector<std::uint8_t>& bytes, const std::string& where) {
  RosMsg msg;
  try {
    ros::serialization::IStream s(bytes.data(), static_cast<std::uint32_t>(bytes.size()));
    ros::serialization::deserialize(s, msg);
  } catch (const std::exception& e) {
    throw IoError(where, std::string("the message does not decode (") + e.what() + ")");
  }
  return msg;
}

void convert(const sensor_msgs::PointCloud2& m, PointCloud2Msg& out) {
  out.header = header(m.header);
  out.height = m.height, out.width = m.width;
  out.fields.clear();
  for (const auto& f : m.fields) out.fields.push_back({f.name, f.offset, f.datatype, f.count});
  out.bigEndian = m.is_bigendian, out.pointStep = m.point_step, out.rowStep = m.row_step;
  out.data = m.data;
  out.dense = m.is_dense;
}
void convert(const sensor_msgs::Image& m, ImageMsg& out) {
  out.header = header(m.header);
  out.height = m.height, out.width = m.width, out.encoding = m.encoding;
  out.bigEndian = m.is_bigendian, out.step = m.step, out.data = m.data;
}
void convert(const sensor_msgs::CompressedImage& m, CompressedImageMsg& out) {
  out.header = header(m.header);
  out.format = m.format, out.data = m.data;
}
void convert(const sensor_msgs::CameraInfo& m, CameraInfoMsg& out) {
  out.header = header(m.header);
  out.height = m.height, out.width = m.width, out.distortionModel = m.distortion_model, out.d = m.D;
  std::copy(m.K.begin(), m.K.end(), out.k.begin());
  std::copy(m.R.begin(), m.R.end(), out.r.begin());
  std::copy(m.P.begin(), m.P.end(), out.p.begin());
}

// The header stamp of a serialised ROS 1 message: seq (uint32), then sec and nsec.
std::int64_t stampOf(const std::uint8_t* data, std::size_t n, std::int64_t fallback) {
  if (n < 12) return fallback;
  std::uint32_t sec, nsec;
  std::memcpy(&sec, data + 4, 4);
  std::memcpy(&nsec, data + 8, 4);
  return static_cast<std::int64_t>(sec) * 1000000000LL + nsec;
}

// Where a message's bytes are: the file offset of its chunk (or of the
// record, outside chunks) and the span inside the decompressed chunk.
struct Location {
  std::uint64_t chunk = 0;  // file offset of the chunk record; 0: bytes straight in the file at `offset`
  std::uint64_t offset = 0, size = 0;
};

// A bag's records, scanned in order (rosbag's format 2.0: int32 header
// length, header fields "name=value" each with an int32 length, int32 data
// length, data).
class RecordScanner {
 public:
  explicit RecordScanner(const std::string& path) : path_(path), in_(path, std::ios::binary) {
    if (!in_) throw IoError(path, "cannot open");
    in_.seekg(0, std::ios::end);
    size_ = static_cast<std::uint64_t>(in_.tellg());
    in_.seekg(0);
    std::string magic(13, '\0');
    in_.read(magic.data(), 13);
    if (magic != "#ROSBAG V2.0\n") throw IoError(path, "not a ROS 1 bag (no '#ROSBAG V2.0' line)");
  }

  struct Topic {
    std::string type;
    std::vector<std::pair<MessageRef, Location>> messages;
  };

  // Reads records until the end or the damage; returns the damage ("" when none).
  std::string scan(std::map<std::string, Topic>& topics) {
    std::uint64_t pos = 13;
    while (pos < size_) {
      std::map<std::string, std::string> fields;
      std::uint64_t dataAt = 0, dataSize = 0;
      if (!record(pos, fields, dataAt, dataSize))
        return "cut at byte " + std::to_string(pos) + " of " + std::to_string(size_) + ": the record there is incomplete";
      const int op = fields.count("op") && !fields["op"].empty() ? static_cast<unsigned char>(fields["op"][0]) : -1;
      if (op == 0x05) {  // chunk
        std::vector<std::uint8_t> chunk;
        const std::string problem = decompress(fields, dataAt, dataSize, chunk);
        if (!problem.empty()) return "the chunk at byte " + std::to_string(pos) + " " + problem;
        scanChunk(chunk, pos, topics);
      } else if (op == 0x07) {
        connection(fields, readBytes(dataAt, dataSize));
      } else if (op == 0x02) {
        message(fields, {0, dataAt, dataSize}, readBytes(dataAt, std::min<std::uint64_t>(dataSize, 12)), topics);
      }
      pos = dataAt + dataSize;
    }
    return "";
  }

  std::vector<std::uint8_t> bytes(const Location& l) {
    if (l.chunk == 0) return readBytes(l.offset, l.size);
    if (cachedChunk_ != l.chunk) {
      std::map<std::string, std::string> fields;
      std::uint64_t dataAt = 0, dataSize = 0;
      record(l.chunk, fields, dataAt, dataSize);
      cache_.clear();
      decompress(fields, dataAt, dataSize, cache_);
      cachedChunk_ = l.chunk;
    }
    return std::vector<std::uint8_t>(cache_.begin() + static_cast<std::ptrdiff_t>(l.offset),
                                     cache_.begin() + static_cast<std::ptrdiff_t>(l.offset + l.size));
  }

 private:
  static bool parseRecord(const std::uint8_t* p, std::uint64_t n, std::uint64_t& used,
                          std::map<std::string, std::string>& fields, std::uint64_t& dataAt, std::uint64_t& dataSize) {
    std::uint32_t headerLen;
    if (n < 4) return false;
    std::memcpy(&headerLen, p, 4);
    if (headerLen > n - 4 || n - 4 - headerLen < 4) return false;
    if (!parseHeaderOnly(p, headerLen, fields)) return false;
    std::uint32_t len;
    std::memcpy(&len, p + 4 + headerLen, 4);
    dataAt = 8 + headerLen;
    dataSize = len;
    if (len > n - dataAt) return false;
    used = dataAt + len;
    return true;
  }

  bool record(std::uint64_t pos, std::map<std::string, std::string>& fields, std::uint64_t& dataAt,
              std::uint64_t& dataSize) {
    if (pos > size_ || size_ - pos < 8) return false;
    std::uint32_t headerLen = 0, dataLen = 0;
    const auto head = readBytes(pos, 4);
    std::memcpy(&headerLen, head.data(), 4);
    if (headerLen > size_ - pos - 8) return false;
    const auto buf = readBytes(pos, 8 + static_cast<std::uint64_t>(headerLen));
    if (buf.size() != 8 + static_cast<std::uint64_t>(headerLen)) return false;
    std::memcpy(&dataLen, buf.data() + 4 + headerLen, 4);
    if (dataLen > size_ - pos - 8 - headerLen) return false;
    if (!parseHeaderOnly(buf.data(), headerLen, fields)) return false;
    dataAt = pos + 8 + headerLen;
    dataSize = dataLen;
    return true;
  }

  static bool parseHeaderOnly(const std::uint8_t* p, std::uint32_t headerLen, std::map<std::string, std::string>& out) {
    for (std::uint64_t i = 4; i < 4 + static_cast<std::uint64_t>(headerLen);) {
      std::uint32_t len;
      if (4 + headerLen - i < 4) return false;
      std::memcpy(&len, p + i, 4);
      i += 4;
      if (len > 4 + headerLen - i) return false;
      const std::string field(reinterpret_cast<const char*>(p + i), len);
      const auto eq = field.find('=');
      if (eq != std::string::npos) out[field.substr(0, eq)] = field.substr(eq + 1);
      i += len;
    }
    return true;
  }

  std::string decompress(std::map<std::string, std::string>& fields, std::uint64_t at, std::uint64_t n,
                         std::vector<std::uint8_t>& out) {
    const std::string compression = fields["compression"];
    std::uint32_t size = 0;
    if (fields["size"].size() == 4) std::memcpy(&size, fields["size"].data(), 4);
    std::vector<std::uint8_t> in = readBytes(at, n);
    if (compression == "none") {
      out = std::move(in);
      return "";
    }
    if (size > (1u << 30)) return "claims " + std::to_string(size) + " bytes uncompressed";
    out.resize(size);
    unsigned int outSize = size;
    int rc = -1;
    if (compression == "bz2")
      rc = BZ2_bzBuffToBuffDecompress(reinterpret_cast<char*>(out.data()), &outSize, reinterpret_cast<char*>(in.data()),
                                      static_cast<unsigned int>(in.size()), 0, 0) == BZ_OK ? 0 : -1;
    else if (compression == "lz4")
      rc = roslz4_buffToBuffDecompress(reinterpret_cast<char*>(in.data()), static_cast<unsigned int>(in.size()),
                                       reinterpret_cast<char*>(out.data()), &outSize) == 0 ? 0 : -1;
    else return "is compressed with '" + compression + "' (read: none, bz2, lz4)";
    if (rc != 0 || outSize != size) return "does not decompress (" + compression + ")";
    return "";
  }

  void scanChunk(const std::vector<std::uint8_t>& chunk, std::uint64_t chunkPos, std::map<std::string, Topic>& topics) {
    std::uint64_t pos = 0;
    while (pos < chunk.size()) {
      std::map<std::string, std::string> fields;
      std::uint64_t used = 0, dataAt = 0, dataSize = 0;
      if (!parseRecord(chunk.data() + pos, chunk.size() - pos, used, fields, dataAt, dataSize)) return;
      const int op = !fields["op"].empty() ? static_cast<unsigned char>(fields["op"][0]) : -1;
      const std::uint8_t* data = chunk.data() + pos + dataAt;
      if (op == 0x07) connection(fields, std::vector<std::uint8_t>(data, data + dataSize));
      if (op == 0x02)
        message(fields, {chunkPos, pos + dataAt, dataSize},
                std::vector<std::uint8_t>(data, data + std::min<std::uint64_t>(dataSize, 12)), topics);
      pos += used;
    }
  }

  void connection(std::map<std::string, std::string>& fields, const std::vector<std::uint8_t>& data) {
    std::uint32_t id = 0;
    if (fields["conn"].size() == 4) std::memcpy(&id, fields["conn"].data(), 4);
    std::map<std::string, std::string> inner;
    std::vector<std::uint8_t> asHeader(4);
    const std::uint32_t n = static_cast<std::uint32_t>(data.size());
    std::memcpy(asHeader.data(), &n, 4);
    asHeader.insert(asHeader.end(), data.begin(), data.end());
    parseHeaderOnly(asHeader.data(), n, inner);
    connections_[id] = {fields["topic"], inner["type"]};
  }

  void message(std::map<std::string, std::string>& fields, const Location& where, const std::vector<std::uint8_t>& head,
               std::map<std::string, Topic>& topics) {
    std::uint32_t id = 0, sec = 0, nsec = 0;
    if (fields["conn"].size() == 4) std::memcpy(&id, fields["conn"].data(), 4);
    if (fields["time"].size() == 8) std::memcpy(&sec, fields["time"].data(), 4), std::memcpy(&nsec, fields["time"].data() + 4, 4);
    const auto c = connections_.find(id);
    if (c == connections_.end()) return;
    Topic& t = topics[c->second.first];
    t.type = c->second.second;
    MessageRef m;
    m.topic = c->second.first;
    m.recordNs = static_cast<std::int64_t>(sec) * 1000000000LL + nsec;
    m.stampNs = stampOf(head.data(), head.size(), m.recordNs);
    t.messages.push_back({m, where});
  }

  std::vector<std::uint8_t> readBytes(std::uint64_t at, std::uint64_t n) {
    std::vector<std::uint8_t> out(n);
    in_.clear();
    in_.seekg(static_cast<std::streamoff>(at));
    in_.read(reinterpret_cast<char*>(out.data()), static_cast<std::streamsize>(n));
    out.resize(static_cast<std::size_t>(in_.gcount()));
    return out;
  }

  std::string path_;
  std::ifstream in_;
  std::uint64_t size_ = 0;
  std::map<std::uint32_t, std::pair<std::string, std::string>> connections_;  // id -> topic, type
  std::vector<std::uint8_t> cache_;
  std::uint64_t cachedChunk_ = ~0ULL;
};

class Ros1Bag final : public IndexedBag {
 public:
  explicit Ros1Bag(std::string path) : IndexedBag(std::move(path)) {
    try {
      bag_.open(path_, rosbag::bagmode::Read);
      view_ = std::make_unique<rosbag::View>(bag_);
      for (const rosbag::MessageInstance& m : *view_) {
        Topic& t = topics_[m.getTopic()];
        t.type = m.getDataType();
        std::vector<std::uint8_t> bytes(m.size());
        ros::serialization::OStream s(bytes.data(), static_cast<std::uint32_t>(bytes.size()));
        m.write(s);
        MessageRef ref;
        ref.topic = m.getTopic();
        ref.recordNs = nanoseconds(m.getTime());
        ref.stampNs = stampOf(bytes.data(), bytes.size(), ref.recordNs);
        ref.handle = instances_.size();
        instances_.push_back(m);
        t.messages.push_back(ref);
      }
      return;
    } catch (const rosbag::BagException& e) {
      libraryError_ = e.what();
    }
    // The index is missing or cut: scan what was written.
    topics_.clear();
    instances_.clear();
    view_.reset();
    scanner_ = std::make_unique<RecordScanner>(path_);
    std::map<std::string, RecordScanner::Topic> scanned;
    std::string cut = scanner_->scan(scanned);
    for (auto& [name, t] : scanned) {
      Topic& mine = topics_[name];
      mine.type = t.type;
      for (auto& [ref, where] : t.messages) {
        ref.handle = locations_.size();
        locations_.push_back(where);
        mine.messages.push_back(ref);
      }
    }
    std::size_t read = locations_.size();
    damage_ = path_ + ": " + (cut.empty() ? "its index is missing" : cut) + " (rosbag: " + libraryError_ + "); " +
              std::to_string(read) + " messages before it are read (`rosbag reindex` repairs the bag)";
  }

  std::string format() const override { return "ROS 1 bag"; }
  void read(const MessageRef& m, PointCloud2Msg& out) const override { decode<sensor_msgs::PointCloud2>(m, out, MsgKind::PointCloud2); }
  void read(const MessageRef& m, ImageMsg& out) const override { decode<sensor_msgs::Image>(m, out, MsgKind::Image); }
  void read(const MessageRef& m, CompressedImageMsg& out) const override {
    decode<sensor_msgs::CompressedImage>(m, out, MsgKind::CompressedImage);
  }
  void read(const MessageRef& m, CameraInfoMsg& out) const override { decode<sensor_msgs::CameraInfo>(m, out, MsgKind::CameraInfo); }

 private:

  template <class RosMsg, class Msg>
  void decode(const MessageRef& m, Msg& out, MsgKind kind) const {
    const std::string where = requireKind(m, kind);
    std::vector<std::uint8_t> bytes;
    if (scanner_) {
      bytes = scanner_->bytes(locations_.at(m.handle));
    } else {
      const rosbag::MessageInstance& mi = instances_.at(m.handle);
      bytes.resize(mi.size());
      ros::serialization::OStream s(bytes.data(), static_cast<std::uint32_t>(bytes.size()));
      try {
        mi.write(s);
      } catch (const std::exception& e) {
        throw IoError(where, std::string("cannot read it (") + e.what() + ")");
      }
    }
    convert(deserialize<RosMsg>(bytes, where), out);
  }

  rosbag::Bag bag_;
  std::unique_ptr<rosbag::View> view_;
  std::vector<rosbag::MessageInstance> instances_;
  std::unique_ptr<RecordScanner> scanner_;
  std::vector<Location> locations_;
  std::string libraryError_;
};

}  // namespace

std::unique_ptr<BagReader> openRos1Bag(const std::string& path) { return std::make_unique<Ros1Bag>(path); }

namespace {

std_msgs::Header rosHeader(const MsgHeader& h) {
  std_msgs::Header out;
  out.stamp.fromNSec(static_cast<std::uint64_t>(h.stampNs));
  out.frame_id = h.frameId;
  return out;
}

sensor_msgs::PointCloud2 toRos(const PointCloud2Msg& m) {
  sensor_msgs::PointCloud2 out;
  out.header = rosHeader(m.header);
  out.height = m.height, out.width = m.width;
  for (const PointField& f : m.fields) {
    sensor_msgs::PointField rf;
    rf.name = f.name, rf.offset = f.offset, rf.datatype = f.datatype, rf.count = f.count;
    out.fields.push_back(rf);
  }
  out.is_bigendian = m.bigEndian, out.point_step = m.pointStep, out.row_step = m.rowStep;
  out.data = m.data, out.is_dense = m.dense;
  return out;
}
sensor_msgs::Image toRos(const ImageMsg& m) {
  sensor_msgs::Image out;
  out.header = rosHeader(m.header);
  out.height = m.height, out.width = m.width, out.encoding = m.encoding;
  out.is_bigendian = m.bigEndian, out.step = m.step, out.data = m.data;
  return out;
}
sensor_msgs::CompressedImage toRos(const CompressedImageMsg& m) {
  sensor_msgs::CompressedImage out;
  out.header = rosHeader(m.header);
  out.format = m.format, out.data = m.data;
  return out;
}
sensor_msgs::CameraInfo toRos(const CameraInfoMsg& m) {
  sensor_msgs::CameraInfo out;
  out.header = rosHeader(m.header);
  out.height = m.height, out.width = m.width, out.distortion_model = m.distortionModel, out.D = m.d;
  std::copy(m.k.begin(), m.k.end(), out.K.begin());
  std::copy(m.r.begin(), m.r.end(), out.R.begin());
  std::copy(m.p.begin(), m.p.end(), out.P.begin());
  return out;
}

}  // namespace

void writeRos1Bag(const std::string& path, const std::vector<OutMessage>& messages, const std::string& compression) {
  const std::string tmp = path + ".orchardlab-tmp";
  try {
    rosbag::Bag bag(tmp, rosbag::bagmode::Write);
    if (compression == "lz4") bag.setCompression(rosbag::compression::LZ4);
    else if (compression == "bz2") bag.setCompression(rosbag::compression::BZ2);
    else if (compression != "none") throw IoError(path, "compression '" + compression + "' (none, bz2 or lz4)");
    for (const OutMessage& m : messages) {
      ros::Time t;
      t.fromNSec(static_cast<std::uint64_t>(m.recordNs));
      std::visit([&](const auto& msg) { bag.write(m.topic, t, toRos(msg)); }, m.msg);
    }
    bag.close();
  } catch (const rosbag::BagException& e) {
    throw IoError(path, std::string("cannot write the bag: ") + e.what());
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) throw IoError(path, "cannot move the bag into place: " + ec.message());
}
#endif

}  // namespace orchard::bag
