#pragma once
// Robot recordings as OrchardLab reads them: a ROS 1 bag (.bag, through
// Debian's rosbag_storage, compressed chunks included; a bag cut short is
// scanned record by record) or a ROS 2 bag (a folder with metadata.yaml and
// sqlite3 .db3 files, or one .db3; CDR messages). MCAP storage is refused
// with the command that converts it.
#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "io/bag/bag_messages.h"

namespace orchard::bag {

struct TopicInfo {
  std::string name, type;
  std::size_t count = 0;
};

// One message: its topic, header stamp and record time (ns), and a handle
// only the reader that listed it understands.
struct MessageRef {
  std::string topic;
  std::int64_t stampNs = 0;
  std::int64_t recordNs = 0;
  std::uint64_t handle = 0;
};

class BagReader {
 public:
  virtual ~BagReader() = default;
  virtual std::string path() const = 0;
  virtual std::string format() const = 0;  // "ROS 1 bag", "ROS 2 bag (sqlite3)"
  virtual std::vector<TopicInfo> topics() const = 0;
  // A topic's messages in record order; empty for a topic the bag lacks.
  virtual std::vector<MessageRef> messages(const std::string& topic) const = 0;
  // Decodes one message; IoError naming the bag, topic and stamp when its type
  // is another or its bytes do not decode.
  virtual void read(const MessageRef& m, PointCloud2Msg& out) const = 0;
  virtual void read(const MessageRef& m, ImageMsg& out) const = 0;
  virtual void read(const MessageRef& m, CompressedImageMsg& out) const = 0;
  virtual void read(const MessageRef& m, CameraInfoMsg& out) const = 0;
  // What could not be read of a damaged bag ("cut at byte 81920 of 90000:
  // the last chunk is incomplete"); empty for a whole bag. The messages
  // before the damage are listed and readable.
  virtual std::string damage() const { return ""; }

  std::string typeOf(const std::string& topic) const;  // "" when absent
};

// What both formats share: the topics and their messages, indexed when the
// bag is opened, and the damage found doing so.
class IndexedBag : public BagReader {
 public:
  std::string path() const override { return path_; }
  std::vector<TopicInfo> topics() const override;
  std::vector<MessageRef> messages(const std::string& topic) const override;
  std::string damage() const override { return damage_; }

 protected:
  explicit IndexedBag(std::string path) : path_(std::move(path)) {}
  struct Topic {
    std::string type;
    std::vector<MessageRef> messages;
  };
  // The message's name for errors; IoError when its topic is not of `kind`.
  std::string requireKind(const MessageRef& m, MsgKind kind) const;
  std::string path_;
  std::map<std::string, Topic> topics_;
  std::string damage_;
};

// "BAG (/zed/points @ 1690000000.123456789)": for messages.
std::string messageName(const BagReader& bag, const MessageRef& m);
std::string stampText(std::int64_t ns);  // "1690000000.123456789"

// .bag, .db3, .mcap, or a folder holding metadata.yaml.
bool isBagPath(const std::string& path);
// IoError naming the path: not a bag, unreadable, MCAP (with the conversion
// command), or built without ROS 1 support.
std::unique_ptr<BagReader> openBag(const std::string& path);

// The formats' own readers (bag_reader.cpp chooses).
std::unique_ptr<BagReader> openRos1Bag(const std::string& path);
std::unique_ptr<BagReader> openRos2Bag(const std::string& path);

}  // namespace orchard::bag
