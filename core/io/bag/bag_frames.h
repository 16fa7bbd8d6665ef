#pragma once
// Frames of a robot recording, named as paths so that every reader, frame
// list, results file and sidecar takes them like files:
//   BAG#TOPIC@SEC.NSEC                 one message (a cloud, an image)
//   BAG#TOPIC@SEC.NSEC+TOPIC2@SEC.NSEC  a pair matched by time stamp: colour
//                                      and depth (RGB-D), or left and right
// e.g. "run.bag#/velodyne_points@1690000000.123456789". The stamp is the
// message header's. ROS names hold no '#', '@' or '+', so the parts split
// unambiguously; the bag path is everything before the last '#'.
// A frame's ground truth lives in a folder beside the bag, by topic and stamp:
//   run.bag.truth/velodyne_points/1690000000.123456789.truth.json
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "framework/cloud.h"
#include "io/bag/bag_reader.h"
#include "rgbd/rgbd_frame.h"

namespace orchard::bag {

struct TopicStamp {
  std::string topic;
  std::int64_t stampNs = 0;
};
struct BagFrameRef {
  std::string bag;
  TopicStamp first;
  std::optional<TopicStamp> second;  // the pair's other message
};

bool isBagFrameRef(const std::string& path);
// nullopt when `path` is no bag frame reference (a plain file).
std::optional<BagFrameRef> parseBagFrameRef(const std::string& path);
std::string bagFrameRefText(const BagFrameRef& ref);
// The sidecar path of a bag frame (see above).
std::string bagFrameSidecar(const BagFrameRef& ref);

// Which messages of a bag are frames.
struct BagSelection {
  std::string topic;      // required
  std::string pairTopic;  // --depth-topic or --right-topic: pair by stamp
  std::size_t every = 1;  // every N-th message of the topic (after from/to)
  double fromS = -1, toS = -1;  // seconds from the topic's first stamp; < 0: open
  double toleranceS = 0.02;     // pairing: stamps at most this far apart
};
struct BagFrames {
  std::vector<std::string> frames;  // references, in stamp order
  std::size_t unmatched = 0;        // messages of either topic left without a partner
  std::string damage;               // the bag's damage(), "" when whole
};
// IoError naming the bag and topic: no such topic (the topics are listed),
// a type no pipeline reads.
BagFrames selectBagFrames(const std::string& bag, const BagSelection& selection);

// What a bag holds, for `bag info` and the GUI's dialog (the bag is kept
// open for its frames).
struct TopicSummary {
  TopicInfo info;
  std::int64_t firstNs = 0, lastNs = 0;  // header stamps; equal when no message
};
struct BagSummary {
  std::string format, damage;
  std::vector<TopicSummary> topics;
  std::int64_t firstNs = 0, lastNs = 0;
  bool empty = true;  // no message at all
};
BagSummary summarizeBag(const std::string& bag);  // IoError naming the bag

// The readers of a reference (the bag stays open for the next frame of it).
PointCloud readBagCloud(const std::string& ref);
cv::Mat readBagColorImage(const std::string& ref);   // the first message
cv::Mat readBagDepthImage(const std::string& ref);   // the pair's second message (or the only one)
// The CameraInfo beside the first message's topic (TOPIC's namespace +
// "/camera_info"), nearest in stamp; IoError when the bag has none there.
CameraIntrinsics readBagIntrinsics(const std::string& ref);
// A rectified stereo rig from the CameraInfos beside a left/right pair's two
// topics (ROS's convention: P = [f 0 cx Tx; 0 f cy 0; 0 0 1 0], the right
// camera's Tx = -f * baseline); IoError when either is missing or unrectified.
struct StereoRig {
  double focal = 0, cx = 0, cy = 0, baseline = 0;
};
StereoRig readBagStereoRig(const std::string& ref);
// Whether the bag has a CameraInfo topic beside the reference's first topic.
bool hasCameraInfo(const std::string& ref);
// A file name that stands for what a reference holds, for the pipelines'
// file-name rules (acceptsFrame, claimsFrame): "frame.pcd" for a PointCloud2,
// "frame.png" for an image or a colour + depth pair, "frame_ref.png" (the
// first image of a stereo pair by the ISCC rule) for a pair of two images.
// A plain path is returned as it is. A bag that cannot be opened gives the
// path back (no pipeline accepts it; loading it names the problem).
std::string frameStandIn(const std::string& path);
// The pair's second message as its own reference (a stereo pair's right
// image); "" when the reference has none.
std::string pairedRef(const std::string& ref);

}  // namespace orchard::bag
