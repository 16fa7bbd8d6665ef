#include "io/bag/bag_frames.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <list>
#include <map>
#include <mutex>

#include "framework/errors.h"

namespace orchard::bag {
namespace fs = std::filesystem;

namespace {

std::optional<TopicStamp> parsePart(const std::string& s) {
  const auto at = s.rfind('@');
  if (at == std::string::npos || at == 0 || s[0] != '/') return std::nullopt;
  const std::string stamp = s.substr(at + 1);
  const auto dot = stamp.find('.');
  if (dot == std::string::npos || dot == 0 || stamp.size() - dot - 1 != 9) return std::nullopt;
  for (std::size_t i = 0; i < stamp.size(); ++i)
    if (i != dot && (stamp[i] < '0' || stamp[i] > '9')) return std::nullopt;
  if (dot > 11) return std::nullopt;
  return TopicStamp{s.substr(0, at), std::atoll(stamp.substr(0, dot).c_str()) * 1000000000LL +
                                         std::atoll(stamp.substr(dot + 1).c_str())};
}

std::string partText(const TopicStamp& t) { return t.topic + "@" + stampText(t.stampNs); }

// Open bags, kept for the next frame of the same recording (a batch reads
// its frames in order). Bag readers are not thread-safe and the GUI loads
// in a worker, so every read holds the lock.
struct OpenBag {
  std::shared_ptr<BagReader> reader;
  std::map<std::string, std::vector<MessageRef>> byStamp;  // topic -> messages sorted by stamp
};
std::mutex gBagsMutex;
// Never destroyed: rosbag_storage's own statics may be gone by the time the
// process's exit would destroy the readers.
auto& gBags = *new std::list<std::pair<std::string, OpenBag>>;  // most recent first
constexpr std::size_t kOpenBags = 4;

OpenBag& openCached(const std::string& path) {
  for (auto it = gBags.begin(); it != gBags.end(); ++it)
    if (it->first == path) {
      gBags.splice(gBags.begin(), gBags, it);
      return gBags.front().second;
    }
  OpenBag b{openBag(path), {}};
  gBags.emplace_front(path, std::move(b));
  if (gBags.size() > kOpenBags) gBags.pop_back();
  return gBags.front().second;
}

const std::vector<MessageRef>& sortedMessages(OpenBag& b, const std::string& topic) {
  auto it = b.byStamp.find(topic);
  if (it == b.byStamp.end()) {
    std::vector<MessageRef> m = b.reader->messages(topic);
    std::stable_sort(m.begin(), m.end(), [](const MessageRef& a, const MessageRef& c) { return a.stampNs < c.stampNs; });
    it = b.byStamp.emplace(topic, std::move(m)).first;
  }
  return it->second;
}

const MessageRef& findMessage(OpenBag& b, const std::string& bagPath, const TopicStamp& t) {
  const auto& list = sortedMessages(b, t.topic);
  const auto it = std::lower_bound(list.begin(), list.end(), t.stampNs,
                                   [](const MessageRef& m, std::int64_t s) { return m.stampNs < s; });
  if (it == list.end() || it->stampNs != t.stampNs)
    throw IoError(bagPath, list.empty() ? "no topic " + t.topic
                                        : "no message on " + t.topic + " stamped " + stampText(t.stampNs));
  return *it;
}

BagFrameRef requireRef(const std::string& ref) {
  auto r = parseBagFrameRef(ref);
  if (!r) throw IoError(ref, "not a bag frame (BAG#TOPIC@SEC.NSEC)");
  return *r;
}

template <class Fn>
auto withMessage(const std::string& ref, bool second, Fn fn) {
  const BagFrameRef r = requireRef(ref);
  const TopicStamp& t = second && r.second ? *r.second : r.first;
  std::lock_guard<std::mutex> lock(gBagsMutex);
  OpenBag& b = openCached(r.bag);
  const MessageRef& m = findMessage(b, r.bag, t);
  return fn(*b.reader, m, ref);
}

cv::Mat readImage(const std::string& ref, bool second, bool depth) {
  return withMessage(ref, second, [depth](const BagReader& bag, const MessageRef& m, const std::string& where) {
    const MsgKind kind = kindOfType(bag.typeOf(m.topic));
    if (kind == MsgKind::CompressedImage) {
      CompressedImageMsg msg;
      bag.read(m, msg);
      return depth ? toDepthImage(msg, where) : toColorImage(msg, where);
    }
    ImageMsg msg;
    bag.read(m, msg);  // IoError naming the type when it is no image
    return depth ? toDepthImage(msg, where) : toColorImage(msg, where);
  });
}

// "/cam/color/image_raw/compressed" -> "/cam/color"
std::string cameraNamespace(std::string topic) {
  for (const char* suffix : {"/compressedDepth", "/compressed"}) {
    const std::string s = suffix;
    if (topic.size() > s.size() && topic.compare(topic.size() - s.size(), s.size(), s) == 0)
      topic.resize(topic.size() - s.size());
  }
  const auto slash = topic.rfind('/');
  return slash == std::string::npos ? "" : topic.substr(0, slash);
}

}  // namespace

bool isBagFrameRef(const std::string& path) { return parseBagFrameRef(path).has_value(); }

std::optional<BagFrameRef> parseBagFrameRef(const std::string& path) {
  const auto hash = path.rfind('#');
  if (hash == std::string::npos || hash == 0) return std::nullopt;
  BagFrameRef r;
  r.bag = path.substr(0, hash);
  const std::string rest = path.substr(hash + 1);
  const auto plus = rest.find('+');
  const auto first = parsePart(rest.substr(0, plus));
  if (!first) return std::nullopt;
  r.first = *first;
  if (plus != std::string::npos) {
    r.second = parsePart(rest.substr(plus + 1));
    if (!r.second) return std::nullopt;
  }
  return r;
}

std::string bagFrameRefText(const BagFrameRef& r) {
  return r.bag + "#" + partText(r.first) + (r.second ? "+" + partText(*r.second) : "");
}

std::string bagFrameSidecar(const BagFrameRef& r) {
  std::string topic = r.first.topic.substr(1);
  std::replace(topic.begin(), topic.end(), '/', '_');
  fs::path bag(r.bag);
  while (!bag.empty() && bag.filename().empty()) bag = bag.parent_path();  // "run_ros2/" -> "run_ros2"
  return (bag.parent_path() / (bag.filename().string() + ".truth") / topic / (stampText(r.first.stampNs) + ".truth.json"))
      .string();
}

BagFrames selectBagFrames(const std::string& bagPath, const BagSelection& s) {
  std::lock_guard<std::mutex> lock(gBagsMutex);
  OpenBag& b = openCached(bagPath);
  const BagReader& bag = *b.reader;
  const auto check = [&](const std::string& topic, const char* option) {
    const std::string type = bag.typeOf(topic);
    if (type.empty()) {
      std::string list;
      for (const TopicInfo& t : bag.topics()) list += (list.empty() ? "" : ", ") + t.name + " (" + t.type + ")";
      throw IoError(bagPath, std::string("no topic ") + topic + " for " + option + " (topics: " +
                                 (list.empty() ? "none" : list) + ")");
    }
    const MsgKind k = kindOfType(type);
    if (k != MsgKind::PointCloud2 && k != MsgKind::Image && k != MsgKind::CompressedImage)
      throw IoError(bagPath, "topic " + topic + " is " + type +
                                 "; frames are sensor_msgs PointCloud2, Image or CompressedImage");
  };
  if (s.topic.empty()) throw ParamError("--topic: give the topic whose messages are the frames (see `bag info`)");
  check(s.topic, "--topic");
  if (!s.pairTopic.empty()) check(s.pairTopic, "the pair");
  if (s.every == 0) throw ParamError("--every: must be at least 1");

  const auto window = [&](const std::vector<MessageRef>& all, std::int64_t origin) {
    std::vector<MessageRef> out;
    for (const MessageRef& m : all) {
      const double t = static_cast<double>(m.stampNs - origin) * 1e-9;
      if ((s.fromS < 0 || t >= s.fromS - 1e-9) && (s.toS < 0 || t <= s.toS + 1e-9)) out.push_back(m);
    }
    return out;
  };
  const auto& all = sortedMessages(b, s.topic);
  BagFrames out;
  out.damage = bag.damage();
  if (all.empty()) return out;
  const std::int64_t origin = all.front().stampNs;
  const std::vector<MessageRef> first = window(all, origin);
  std::vector<std::pair<MessageRef, std::optional<MessageRef>>> frames;
  if (s.pairTopic.empty()) {
    for (const MessageRef& m : first) frames.emplace_back(m, std::nullopt);
  } else {
    // Nearest partner within the tolerance, each partner used once, in order.
    const std::vector<MessageRef> second = window(sortedMessages(b, s.pairTopic), origin);
    const auto tolerance = static_cast<std::int64_t>(std::llround(s.toleranceS * 1e9));
    std::vector<bool> used(second.size(), false);
    std::size_t j = 0;
    for (const MessageRef& m : first) {
      while (j < second.size() && second[j].stampNs < m.stampNs - tolerance) ++j;
      std::size_t best = second.size();
      for (std::size_t k = j; k < second.size() && second[k].stampNs <= m.stampNs + tolerance; ++k)
        if (!used[k] && (best == second.size() ||
                         std::llabs(second[k].stampNs - m.stampNs) < std::llabs(second[best].stampNs - m.stampNs)))
          best = k;
      if (best == second.size()) {
        ++out.unmatched;
        continue;
      }
      used[best] = true;
      frames.emplace_back(m, second[best]);
    }
    out.unmatched += static_cast<std::size_t>(std::count(used.begin(), used.end(), false));
  }
  for (std::size_t i = 0; i < frames.size(); i += s.every) {
    BagFrameRef r{bagPath, {frames[i].first.topic, frames[i].first.stampNs}, std::nullopt};
    if (frames[i].second) r.second = TopicStamp{frames[i].second->topic, frames[i].second->stampNs};
    out.frames.push_back(bagFrameRefText(r));
  }
  return out;
}

BagSummary summarizeBag(const std::string& bagPath) {
  std::lock_guard<std::mutex> lock(gBagsMutex);
  OpenBag& b = openCached(bagPath);
  BagSummary out;
  out.format = b.reader->format();
  out.damage = b.reader->damage();
  for (const TopicInfo& t : b.reader->topics()) {
    TopicSummary s{t, 0, 0};
    const auto& list = sortedMessages(b, t.name);
    if (!list.empty()) {
      s.firstNs = list.front().stampNs, s.lastNs = list.back().stampNs;
      out.firstNs = out.empty ? s.firstNs : std::min(out.firstNs, s.firstNs);
      out.lastNs = out.empty ? s.lastNs : std::max(out.lastNs, s.lastNs);
      out.empty = false;
    }
    out.topics.push_back(s);
  }
  return out;
}

PointCloud readBagCloud(const std::string& ref) {
  return withMessage(ref, false, [](const BagReader& bag, const MessageRef& m, const std::string& where) {
    PointCloud2Msg msg;
    bag.read(m, msg);
    return toCloud(msg, where);
  });
}

cv::Mat readBagColorImage(const std::string& ref) { return readImage(ref, false, false); }
cv::Mat readBagDepthImage(const std::string& ref) { return readImage(ref, true, true); }

namespace {

// The CameraInfo nearest in stamp on the namespace of `t`'s topic; the lock is held.
CameraInfoMsg cameraInfoBeside(const BagFrameRef& r, const TopicStamp& t, const std::string& ref, std::string& where) {
  OpenBag& b = openCached(r.bag);
  const std::string info = cameraNamespace(t.topic) + "/camera_info";
  const auto& list = sortedMessages(b, info);
  if (list.empty() || kindOfType(b.reader->typeOf(info)) != MsgKind::CameraInfo)
    throw IoError(ref, "no intrinsics: the bag has no CameraInfo on " + info);
  const MessageRef* nearest = &list.front();
  for (const MessageRef& m : list)
    if (std::llabs(m.stampNs - t.stampNs) < std::llabs(nearest->stampNs - t.stampNs)) nearest = &m;
  CameraInfoMsg msg;
  b.reader->read(*nearest, msg);
  where = messageName(*b.reader, *nearest);
  return msg;
}

}  // namespace

CameraIntrinsics readBagIntrinsics(const std::string& ref) {
  const BagFrameRef r = requireRef(ref);
  std::lock_guard<std::mutex> lock(gBagsMutex);
  std::string where;
  const CameraInfoMsg msg = cameraInfoBeside(r, r.first, ref, where);
  return toIntrinsics(msg, where);
}

StereoRig readBagStereoRig(const std::string& ref) {
  const BagFrameRef r = requireRef(ref);
  if (!r.second) throw IoError(ref, "a single image; a stereo rig needs the left and right messages");
  std::lock_guard<std::mutex> lock(gBagsMutex);
  std::string whereLeft, whereRight;
  const CameraInfoMsg left = cameraInfoBeside(r, r.first, ref, whereLeft);
  const CameraInfoMsg right = cameraInfoBeside(r, *r.second, ref, whereRight);
  if (!(left.p[0] > 0) || !(right.p[0] > 0))
    throw IoError(!(left.p[0] > 0) ? whereLeft : whereRight, "CameraInfo without a projection matrix P (not rectified)");
  StereoRig rig{left.p[0], left.p[2], left.p[6], -right.p[3] / right.p[0]};
  if (!(rig.baseline > 0))
    throw IoError(whereRight, "the right CameraInfo's P gives no positive baseline (P[3] = -f * baseline)");
  return rig;
}

bool hasCameraInfo(const std::string& ref) {
  const BagFrameRef r = requireRef(ref);
  std::lock_guard<std::mutex> lock(gBagsMutex);
  OpenBag& b = openCached(r.bag);
  return kindOfType(b.reader->typeOf(cameraNamespace(r.first.topic) + "/camera_info")) == MsgKind::CameraInfo;
}

std::string frameStandIn(const std::string& path) {
  const auto r = parseBagFrameRef(path);
  if (!r) return path;
  try {
    std::lock_guard<std::mutex> lock(gBagsMutex);
    OpenBag& b = openCached(r->bag);
    if (kindOfType(b.reader->typeOf(r->first.topic)) == MsgKind::PointCloud2) return "frame.pcd";
    // A pair is colour + depth when its second topic is a depth image by
    // name (REP 118's .../depth/..., depth_registered) -- the message's
    // encoding would need a read; otherwise it is a stereo pair.
    if (!r->second || r->second->topic.find("depth") != std::string::npos) return "frame.png";
    return "frame_ref.png";
  } catch (const Error&) {
    return path;
  }
}

std::string pairedRef(const std::string& ref) {
  const auto r = parseBagFrameRef(ref);
  if (!r || !r->second) return "";
  return bagFrameRefText({r->bag, *r->second, std::nullopt});
}

}  // namespace orchard::bag
