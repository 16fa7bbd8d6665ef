// Robot recordings as frame sources: bags the tests write themselves (ROS 1
// through rosbag_storage with lz4 and bz2 chunks, ROS 2 as sqlite3 + CDR)
// give the same detections as the same data from files; pairs are matched by
// stamp and the unmatched messages counted; a bag cut short gives the frames
// before the cut and one clear error.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "annotation/frame_truth.h"
#include "batch_frames.h"
#include "cli_run.h"
#include "framework/errors.h"
#include "io/bag/bag_frames.h"
#include "io/bag/bag_reader.h"
#include "io/bag/bag_writer.h"
#include "io/bag/cdr.h"
#include "io/cloud_io.h"
#include "rgbd/rgbd_io.h"
#include "test_temp.h"

namespace {

namespace fs = std::filesystem;
using namespace orchard;
using orchard::testing::CliRun;

std::string tmp(const std::string& name) { return orchard::testing::scratchPath("orchard_bags", name); }

constexpr std::int64_t kStart = 1690000000LL * 1000000000LL;  // stamps near 2023-07-22
constexpr std::int64_t kFramePeriod = 100000000LL;              // 10 Hz

TEST(Cdr, EveryMessageRoundTripsAndACutOneIsRefused) {
  bag::CameraInfoMsg info = bag::cameraInfoMessage({600, 601, 320.5, 240.25, 640, 480, 0.001}, kStart + 7, "cam", 0.12);
  std::vector<std::uint8_t> bytes = bag::encodeCdr(info);
  bag::CameraInfoMsg back;
  bag::decodeCdr(bytes, back, "info");
  EXPECT_EQ(back.header.stampNs, kStart + 7);
  EXPECT_EQ(back.header.frameId, "cam");
  EXPECT_EQ(back.k, info.k);
  EXPECT_EQ(back.p, info.p);
  EXPECT_EQ(back.d, info.d);
  EXPECT_EQ(bag::cdrStampNs(bytes.data(), 12, "info"), kStart + 7);

  PointCloud c;
  c.points = {{1, 2, 3}, {4, 5, 6}, {NAN, NAN, NAN}, {7, 8, 9}};
  c.rgb = {0x102030, 0x405060, 0, 0x708090};
  c.width = 2, c.height = 2;
  bytes = bag::encodeCdr(bag::cloudMessage(c, kStart, "base"));
  bag::PointCloud2Msg cloud;
  bag::decodeCdr(bytes, cloud, "cloud");
  const PointCloud got = bag::toCloud(cloud, "cloud");
  ASSERT_EQ(got.size(), 4u);
  EXPECT_EQ(got.width, 2u);
  EXPECT_EQ(got.height, 2u);
  EXPECT_EQ(got.points[3], c.points[3]);
  EXPECT_FALSE(got.points[2].allFinite());
  EXPECT_EQ(got.rgb, c.rgb);
  // Every cut of the message is an IoError naming it, never a read past the end.
  for (std::size_t n = 0; n < bytes.size(); n += 7) {
    std::vector<std::uint8_t> cut(bytes.begin(), bytes.begin() + static_cast<std::ptrdiff_t>(n));
    bag::PointCloud2Msg m;
    try {
      bag::decodeCdr(cut, m, "cut cloud");
      bag::toCloud(m, "cut cloud");
      ADD_FAILURE() << "a cloud cut at " << n << " of " << bytes.size() << " bytes decoded";
    } catch (const IoError& e) {
      EXPECT_EQ(std::string(e.what()).rfind("cut cloud: ", 0), 0u) << e.what();
    }
  }
}

// The fuzz target's seeds (tests/fuzz/corpus/bag_messages: a type byte, then
// CDR) are valid messages, so fuzzing starts from inputs that decode.
TEST(Cdr, TheFuzzSeedsAreValidMessages) {
  const fs::path dir = fs::path(ORCHARD_SOURCE_DIR) / "tests/fuzz/corpus/bag_messages";
  int n = 0;
  for (const auto& e : fs::directory_iterator(dir)) {
    std::ifstream in(e.path(), std::ios::binary);
    std::vector<std::uint8_t> bytes((std::istreambuf_iterator<char>(in)), {});
    ASSERT_GE(bytes.size(), 5u);
    const std::uint8_t kind = bytes[0];
    bytes.erase(bytes.begin());
    const std::string name = e.path().filename().string();
    if (kind == 0) {
      bag::PointCloud2Msg m;
      bag::decodeCdr(bytes, m, name);
      EXPECT_GT(bag::toCloud(m, name).size(), 0u) << name;
    } else if (kind == 1) {
      bag::ImageMsg m;
      bag::decodeCdr(bytes, m, name);
      if (m.encoding == "rgb8") EXPECT_EQ(bag::toColorImage(m, name).cols, 4) << name;
      else EXPECT_GT(bag::toDepthImage(m, name).cols, 0) << name;
    } else if (kind == 2) {
      bag::CompressedImageMsg m;
      bag::decodeCdr(bytes, m, name);
      EXPECT_EQ(m.format, "png") << name;
    } else {
      bag::CameraInfoMsg m;
      bag::decodeCdr(bytes, m, name);
      EXPECT_DOUBLE_EQ(bag::toIntrinsics(m, name).fx, 600) << name;
      EXPECT_DOUBLE_EQ(m.p[3], -72) << name;
    }
    ++n;
  }
  EXPECT_EQ(n, 7);
}

#ifdef ORCHARD_CLI
CliRun cli(const std::string& args) { return orchard::testing::runCli(ORCHARD_CLI, args); }

nlohmann::json readJson(const std::string& path) {
  std::ifstream in(path);
  return nlohmann::json::parse(in);
}

std::vector<std::string> cloudFiles(int n) {
  const std::string dir = orchard::testing::batchFrames(ORCHARD_CLI);
  std::vector<std::string> out;
  for (int i = 0; i < n; ++i) {
    char name[32];
    std::snprintf(name, sizeof name, "/frame_%02d.pcd", i);
    out.push_back(dir + name);
  }
  return out;
}

// Three orchard clouds as a driver publishes them, plus an IMU-like topic of
// another type (a frame source must not trip over it).
std::vector<bag::OutMessage> cloudMessages(const std::vector<std::string>& files) {
  std::vector<bag::OutMessage> out;
  for (std::size_t i = 0; i < files.size(); ++i) {
    const std::int64_t stamp = kStart + static_cast<std::int64_t>(i) * kFramePeriod;
    out.push_back({"/zed/points", stamp + 3000000, bag::cloudMessage(loadCloud(files[i]), stamp, "zed")});
    out.push_back({"/zed/left/camera_info", stamp + 1000000,
                   bag::cameraInfoMessage({700, 700, 320, 180, 640, 360, 0.001}, stamp, "zed")});
  }
  return out;
}

std::string detections(const std::string& resultsFile) {
  const auto j = readJson(resultsFile);
  nlohmann::json d = nlohmann::json::array();
  for (const auto& f : j["frames"]) d.push_back(f.value("detections", nlohmann::json()));
  return d.dump();
}

void expectSameCloudRuns(const std::string& bagPath, const std::vector<std::string>& files) {
  const std::string fromFiles = tmp(fs::path(bagPath).filename().string() + "_files.json");
  const std::string fromBag = tmp(fs::path(bagPath).filename().string() + "_bag.json");
  std::string list;
  for (const auto& f : files) list += " " + f;
  CliRun r = cli("run" + list + " --no-gt --seed 5 --out " + fromFiles);
  ASSERT_EQ(r.status, 0) << r.output;
  r = cli("run " + bagPath + " --topic /zed/points --no-gt --seed 5 --out " + fromBag);
  ASSERT_EQ(r.status, 0) << r.output;
  const auto j = readJson(fromBag);
  EXPECT_EQ(j["pipeline"], "trunks");  // inferred from the topic's type
  ASSERT_EQ(j["frames"].size(), files.size());
  EXPECT_EQ(j["frames"][1]["file"], bagPath + "#/zed/points@1690000000.100000000");
  ASSERT_NE(detections(fromFiles), "[null,null,null]");
  EXPECT_EQ(detections(fromBag), detections(fromFiles)) << bagPath;
}

TEST(Bags, ARos1BagOfPointCloudsDetectsAsTheFilesDo) {
  const auto files = cloudFiles(3);
  for (const char* compression : {"lz4", "bz2", "none"}) {
    const std::string bagPath = tmp(std::string("clouds_") + compression + ".bag");
    bag::writeRos1Bag(bagPath, cloudMessages(files), compression);
    const CliRun info = cli("bag info " + bagPath);
    ASSERT_EQ(info.status, 0) << info.output;
    EXPECT_NE(info.output.find("ROS 1 bag"), std::string::npos) << info.output;
    EXPECT_NE(info.output.find("/zed/points"), std::string::npos) << info.output;
    const std::string points = info.output.substr(info.output.find("  /zed/points "));
    EXPECT_EQ(points.substr(0, points.find('\n')).find("sensor_msgs/PointCloud2"), 25u) << info.output;
    EXPECT_NE(points.substr(0, points.find('\n')).find(" 3 messages"), std::string::npos) << info.output;
    EXPECT_NE(info.output.find("stamps 1690000000.000000000 to 1690000000.200000000 (0.200 s)"), std::string::npos)
        << info.output;
    expectSameCloudRuns(bagPath, files);
  }
}

TEST(Bags, ARos2BagOfPointCloudsDetectsAsTheFilesDo) {
  const auto files = cloudFiles(3);
  const std::string bagPath = tmp("clouds_ros2");
  bag::writeRos2Bag(bagPath, cloudMessages(files));
  ASSERT_TRUE(fs::exists(bagPath + "/metadata.yaml"));
  const CliRun info = cli("bag info " + bagPath + " --json");
  ASSERT_EQ(info.status, 0) << info.output;
  const auto j = nlohmann::json::parse(info.output);
  EXPECT_EQ(j["format"], "ROS 2 bag (sqlite3)");
  ASSERT_EQ(j["topics"].size(), 2u);
  EXPECT_EQ(j["topics"][1]["topic"], "/zed/points");
  EXPECT_EQ(j["topics"][1]["type"], "sensor_msgs/msg/PointCloud2");
  EXPECT_EQ(j["topics"][1]["messages"], 3);
  expectSameCloudRuns(bagPath, files);
  // --every, --from and --to choose among the messages.
  CliRun r = cli("run " + bagPath + " --topic /zed/points --no-gt --every 2 --out " + tmp("every.json"));
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_EQ(readJson(tmp("every.json"))["frames"].size(), 2u);
  r = cli("run " + bagPath + " --topic /zed/points --no-gt --from 0.05 --to 0.15 --out " + tmp("window.json"));
  ASSERT_EQ(r.status, 0) << r.output;
  ASSERT_EQ(readJson(tmp("window.json"))["frames"].size(), 1u);
  EXPECT_EQ(readJson(tmp("window.json"))["frames"][0]["file"], bagPath + "#/zed/points@1690000000.100000000");
  // A topic it lacks lists those it has; a topic of another type is refused.
  r = cli("run " + bagPath + " --topic /velodyne_points --no-gt");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.output.find(bagPath + ": no topic /velodyne_points for --topic (topics: /zed/left/camera_info "
                                    "(sensor_msgs/msg/CameraInfo), /zed/points (sensor_msgs/msg/PointCloud2))"),
            std::string::npos)
      << r.output;
  r = cli("run " + bagPath + " --topic /zed/left/camera_info --no-gt");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.output.find("is sensor_msgs/msg/CameraInfo; frames are"), std::string::npos) << r.output;
  r = cli("run " + bagPath + " --no-gt");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.output.find("a recording; give --topic (its topics: "), std::string::npos) << r.output;
}

// Ground truth of a bag frame lives beside the bag, by topic and stamp; eval
// over the bag scores as eval over the files with their sidecars.
TEST(Bags, BagFramesAreScoredAgainstSidecarsBesideTheBag) {
  const auto files = cloudFiles(3);
  const std::string bagPath = tmp("scored.bag");
  bag::writeRos1Bag(bagPath, cloudMessages(files));
  for (std::size_t i = 0; i < files.size(); ++i) {
    const std::string ref = bagPath + "#/zed/points@" + bag::stampText(kStart + static_cast<std::int64_t>(i) * kFramePeriod);
    const std::string sidecar = sidecarPathFor(ref);
    EXPECT_EQ(sidecar, tmp("scored.bag.truth") + "/zed_points/" + bag::stampText(kStart + static_cast<std::int64_t>(i) * kFramePeriod) + ".truth.json");
    fs::create_directories(fs::path(sidecar).parent_path());
    fs::copy_file(fs::path(files[i]).replace_extension(".truth.json"), sidecar, fs::copy_options::overwrite_existing);
  }
  std::string list;
  for (const auto& f : files) list += " " + f;
  const CliRun fromFiles = cli("eval" + list + " --seed 5");
  const CliRun fromBag = cli("eval " + bagPath + " --topic /zed/points --seed 5");
  ASSERT_EQ(fromFiles.status, 0) << fromFiles.output;
  ASSERT_EQ(fromBag.status, 0) << fromBag.output;
  const auto table = [](const std::string& s) { return s.substr(s.find("| |")); };
  EXPECT_EQ(table(fromBag.output), table(fromFiles.output));
}

// An RGB-D camera's colour and depth topics, stamped 4 ms apart, with its
// CameraInfo; one depth message has no colour partner.
TEST(Bags, AnRgbdPairFromABagDetectsApplesAsTheFilesDo) {
  const std::string dir = tmp("apples/");
  ASSERT_EQ(cli("synth apples --seed 3 --out " + dir).status, 0);
  const std::string color = dir + "apples_s3_C.png";
  const RgbdFrame frame = readRgbdFrameBeside(color);
  std::vector<bag::OutMessage> m;
  for (int i = 0; i < 2; ++i) {
    const std::int64_t t = kStart + i * kFramePeriod;
    m.push_back({"/cam/color/image_raw", t, bag::colorMessage(frame.color, t, "cam")});
    m.push_back({"/cam/color/camera_info", t, bag::cameraInfoMessage(frame.intrinsics, t, "cam")});
    m.push_back({"/cam/depth/image_raw", t + 4000000, bag::depthMessage(frame.depth, t + 4000000, "cam")});
  }
  m.push_back({"/cam/depth/image_raw", kStart + 5 * kFramePeriod, bag::depthMessage(frame.depth, kStart + 5 * kFramePeriod, "cam")});
  for (const bool ros2 : {false, true}) {
    const std::string bagPath = tmp(ros2 ? "rgbd_ros2" : "rgbd.bag");
    if (ros2) bag::writeRos2Bag(bagPath, m);
    else bag::writeRos1Bag(bagPath, m);
    CliRun r = cli("run " + color + " --no-gt --out " + tmp("rgbd_files.json"));
    ASSERT_EQ(r.status, 0) << r.output;
    r = cli("run " + bagPath + " --pipeline apples --topic /cam/color/image_raw --depth-topic /cam/depth/image_raw "
            "--no-gt --out " + tmp("rgbd_bag.json"));
    ASSERT_EQ(r.status, 0) << r.output;
    EXPECT_NE(r.output.find("1 messages of /cam/color/image_raw and /cam/depth/image_raw had no partner within 0.02 s "
                            "and were dropped"),
              std::string::npos)
        << r.output;
    const auto files = readJson(tmp("rgbd_files.json")), bagged = readJson(tmp("rgbd_bag.json"));
    ASSERT_EQ(bagged["frames"].size(), 2u);
    ASSERT_FALSE(files["frames"][0]["apples"].empty());
    EXPECT_EQ(bagged["frames"][0]["apples"], files["frames"][0]["apples"]);
    EXPECT_EQ(bagged["frames"][1]["apples"], files["frames"][0]["apples"]);
    // The convex-surface pipeline takes the same pair as a depth image with
    // its colour: the same segments as from the files.
    // (1.5 m: the synthetic tree stands beyond the paper's 0.6 m working range.)
    r = cli("run " + color + " --pipeline convex --set max_range=1.5 --no-gt --out " + tmp("convex_files.json"));
    ASSERT_EQ(r.status, 0) << r.output;
    r = cli("run " + bagPath + " --pipeline convex --topic /cam/color/image_raw --depth-topic /cam/depth/image_raw "
            "--set max_range=1.5 --no-gt --out " + tmp("convex_bag.json"));
    ASSERT_EQ(r.status, 0) << r.output;
    const auto results = [](nlohmann::json f) {
      for (const char* key : {"file", "depth", "timings_ms", "repeat", "stages"}) f.erase(key);
      return f.dump();
    };
    const auto convexFiles = readJson(tmp("convex_files.json")), convexBag = readJson(tmp("convex_bag.json"));
    ASSERT_EQ(convexBag["frames"].size(), 2u);
    EXPECT_FALSE(convexFiles["frames"][0]["segments"].empty());
    EXPECT_EQ(results(convexBag["frames"][0]), results(convexFiles["frames"][0]));
    // Outside the tolerance nothing pairs.
    r = cli("run " + bagPath + " --pipeline apples --topic /cam/color/image_raw --depth-topic /cam/depth/image_raw "
            "--pair-tolerance 0.001 --no-gt");
    EXPECT_EQ(r.status, 2) << r.output;
    EXPECT_NE(r.output.find("no message of /cam/color/image_raw is a frame"), std::string::npos) << r.output;
  }
}

// A stereo rig's left and right topics with their CameraInfos (the right
// one's P carries the baseline), as raw images in a ROS 1 bag and as
// PNG-compressed ones in a ROS 2 bag: the same trunk masks as the files.
TEST(Bags, AStereoPairFromABagSegmentsAsTheFilesDo) {
  const std::string dir = tmp("stereo/");
  ASSERT_EQ(cli("synth stereo --seed 2 --disparity 30 --out " + dir).status, 0);
  const cv::Mat left = cv::imread(dir + "stereo_s2_ref.png"), right = cv::imread(dir + "stereo_s2_tar.png");
  ASSERT_FALSE(left.empty());
  CliRun r = cli("stereo run " + dir + "stereo_s2_ref.png " + dir + "stereo_s2_tar.png --no-gt --mask-out " +
                 tmp("mask_files.png"));
  ASSERT_EQ(r.status, 0) << r.output;
  const cv::Mat a = cv::imread(tmp("mask_files.png"), cv::IMREAD_GRAYSCALE);
  ASSERT_FALSE(a.empty());
  EXPECT_GT(cv::countNonZero(a), 0);
  const CameraIntrinsics k{500, 500, left.cols / 2.0, left.rows / 2.0, left.cols, left.rows, 0.001};
  const auto png = [](const cv::Mat& image, std::int64_t t) {
    bag::CompressedImageMsg m;
    m.header = {t, "cam"};
    m.format = "bgr8; png compressed";
    cv::imencode(".png", image, m.data);
    return m;
  };
  for (const bool ros2 : {false, true}) {
    std::vector<bag::OutMessage> m = {
        {"/stereo/left/camera_info", kStart, bag::cameraInfoMessage(k, kStart, "left")},
        {"/stereo/right/camera_info", kStart, bag::cameraInfoMessage(k, kStart, "right", 0.12)}};
    if (ros2) {
      m.push_back({"/stereo/left/image_rect/compressed", kStart, png(left, kStart)});
      m.push_back({"/stereo/right/image_rect/compressed", kStart + 1000000, png(right, kStart + 1000000)});
    } else {
      m.push_back({"/stereo/left/image_rect", kStart, bag::colorMessage(left, kStart, "left")});
      m.push_back({"/stereo/right/image_rect", kStart + 1000000, bag::colorMessage(right, kStart + 1000000, "right")});
    }
    const std::string bagPath = tmp(ros2 ? "stereo_ros2" : "stereo.bag"), suffix = ros2 ? "/compressed" : "";
    if (ros2) bag::writeRos2Bag(bagPath, m);
    else bag::writeRos1Bag(bagPath, m);
    r = cli("run " + bagPath + " --pipeline stereo --topic /stereo/left/image_rect" + suffix +
            " --right-topic /stereo/right/image_rect" + suffix + " --no-gt --mask-out " + tmp("mask_bag.png") +
            " --out " + tmp("stereo_bag.json"));
    ASSERT_EQ(r.status, 0) << r.output;
    const cv::Mat b = cv::imread(tmp("mask_bag.png"), cv::IMREAD_GRAYSCALE);
    ASSERT_EQ(a.size(), b.size());
    EXPECT_EQ(cv::countNonZero(a != b), 0) << bagPath;
    // The rig came from the CameraInfos (beside .../image_rect/compressed too):
    // f = 500 px, baseline 0.12 m.
    const auto c = bag::readBagStereoRig(readJson(tmp("stereo_bag.json"))["frames"][0]["file"].get<std::string>());
    EXPECT_DOUBLE_EQ(c.focal, 500);
    EXPECT_DOUBLE_EQ(c.baseline, 0.12);
  }
}

// A recording cut short (the recorder was killed): the frames before the cut
// are read, and one error says what was lost.
TEST(Bags, ABagCutShortGivesTheFramesBeforeTheCutAndOneError) {
  const auto files = cloudFiles(4);
  std::vector<bag::OutMessage> m;
  for (std::size_t i = 0; i < files.size(); ++i) {
    const std::int64_t t = kStart + static_cast<std::int64_t>(i) * kFramePeriod;
    m.push_back({"/zed/points", t, bag::cloudMessage(loadCloud(files[i]), t, "zed")});
  }
  const auto cut = [](const std::string& from, const std::string& to, double keep) {
    const auto size = fs::file_size(from);
    fs::copy_file(from, to, fs::copy_options::overwrite_existing);
    fs::resize_file(to, static_cast<std::uintmax_t>(static_cast<double>(size) * keep));
  };
  // ROS 1, uncompressed chunks of about one cloud each: cut in the third.
  const std::string whole = tmp("whole.bag"), cutBag = tmp("cut.bag");
  bag::writeRos1Bag(whole, m, "none");
  cut(whole, cutBag, 0.6);
  // ROS 2: the database cut.
  const std::string whole2 = tmp("whole_ros2"), cut2 = tmp("cut_ros2");
  bag::writeRos2Bag(whole2, m);
  fs::remove_all(cut2);
  fs::create_directories(cut2);
  fs::copy_file(whole2 + "/metadata.yaml", cut2 + "/metadata.yaml");
  cut(whole2 + "/whole_ros2_0.db3", cut2 + "/whole_ros2_0.db3", 0.6);
  for (const std::string& bagPath : {cutBag, cut2}) {
    const CliRun r = cli("run " + bagPath + " --topic /zed/points --no-gt --out " + tmp("cut.json"));
    EXPECT_EQ(r.status, 4) << bagPath << "\n" << r.output;  // some frames lost
    std::size_t errors = 0;
    for (std::size_t at = r.output.find("error: "); at != std::string::npos; at = r.output.find("error: ", at + 1)) ++errors;
    EXPECT_EQ(errors, 1u) << r.output;
    EXPECT_NE(r.output.find("error: " + bagPath), std::string::npos) << r.output;
    const auto j = readJson(tmp("cut.json"));
    EXPECT_GE(j["frames"].size(), 1u) << r.output;
    EXPECT_LT(j["frames"].size(), 4u) << r.output;
    for (const auto& f : j["frames"]) EXPECT_FALSE(f.contains("error")) << f.dump();
  }
  const CliRun info = cli("bag info " + cutBag);
  EXPECT_EQ(info.status, 4);
  EXPECT_NE(info.output.find("cut at byte"), std::string::npos) << info.output;
  EXPECT_NE(info.output.find("rosbag reindex"), std::string::npos) << info.output;
}

TEST(Bags, McapAndNonBagsAreRefusedByName) {
  const std::string mcap = tmp("run.mcap");
  std::ofstream(mcap) << "\x89MCAP0\r\n";
  CliRun r = cli("bag info " + mcap);
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.output.find(mcap + ": a ROS 2 bag in MCAP storage"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("ros2 bag convert"), std::string::npos) << r.output;
  const std::string folder = tmp("mcap_bag");
  fs::create_directories(folder);
  std::ofstream(folder + "/metadata.yaml") << "rosbag2_bagfile_information:\n  version: 5\n  storage_identifier: mcap\n";
  r = cli("bag info " + folder);
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.output.find("ros2 bag convert"), std::string::npos) << r.output;
  std::ofstream(folder + "/metadata.yaml") << "rosbag2_bagfile_information:\n  storage_identifier: sqlite3\n"
                                              "  compression_format: zstd\n  compression_mode: FILE\n";
  r = cli("bag info " + folder);
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.output.find("compressed with zstd"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("ros2 bag convert"), std::string::npos) << r.output;
  const std::string fake = tmp("fake.bag");
  std::ofstream(fake) << "not a bag at all";
  r = cli("bag info " + fake);
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.output.find(fake + ": "), std::string::npos) << r.output;
  EXPECT_EQ(r.output.find("terminate"), std::string::npos) << r.output;
}
#endif

}  // namespace
