#include "io/bag/bag_reader.h"

#include <cstdio>
#include <filesystem>

#include "framework/errors.h"

namespace orchard::bag {
namespace fs = std::filesystem;

namespace {
std::string lowerExtension(const std::string& path) {
  std::string e = fs::path(path).extension().string();
  for (char& c : e) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return e;
}
}  // namespace

std::string BagReader::typeOf(const std::string& topic) const {
  for (const TopicInfo& t : topics())
    if (t.name == topic) return t.type;
  return "";
}

std::vector<TopicInfo> IndexedBag::topics() const {
  std::vector<TopicInfo> out;
  for (const auto& [name, t] : topics_) out.push_back({name, t.type, t.messages.size()});
  return out;
}

std::vector<MessageRef> IndexedBag::messages(const std::string& topic) const {
  const auto it = topics_.find(topic);
  return it == topics_.end() ? std::vector<MessageRef>{} : it->second.messages;
}

std::string IndexedBag::requireKind(const MessageRef& m, MsgKind kind) const {
  std::string where = messageName(*this, m);
  const auto t = topics_.find(m.topic);
  if (t == topics_.end() || kindOfType(t->second.type) != kind)
    throw IoError(where, "the topic's type is " + (t == topics_.end() ? std::string("unknown") : t->second.type));
  return where;
}

std::string stampText(std::int64_t ns) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%lld.%09lld", static_cast<long long>(ns / 1000000000LL),
                static_cast<long long>(ns % 1000000000LL));
  return buf;
}

std::string messageName(const BagReader& bag, const MessageRef& m) {
  return bag.path() + " (" + m.topic + " @ " + stampText(m.stampNs) + ")";
}

bool isBagPath(const std::string& path) {
  const std::string e = lowerExtension(path);
  std::error_code ec;
  return e == ".bag" || e == ".db3" || e == ".mcap" ||
         (fs::is_directory(path, ec) && fs::exists(fs::path(path) / "metadata.yaml", ec));
}

std::unique_ptr<BagReader> openBag(const std::string& path) {
  std::error_code ec;
  if (!fs::exists(path, ec)) throw IoError(path, "no such bag");
  const std::string e = lowerExtension(path);
  if (e == ".mcap")
    throw IoError(path, "a ROS 2 bag in MCAP storage, which OrchardLab does not read; convert it to sqlite3 with "
                        "`ros2 bag convert -i BAG -o out.yaml` (out.yaml: output_bags: [{uri: BAG_sqlite, "
                        "storage_id: sqlite3}])");
  if (e == ".bag") return openRos1Bag(path);
  if (e == ".db3" || fs::is_directory(path, ec)) return openRos2Bag(path);
  throw IoError(path, "not a bag (.bag for ROS 1; a folder with metadata.yaml, or a .db3, for ROS 2)");
}

}  // namespace orchard::bag
