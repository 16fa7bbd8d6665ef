// Rendered stereo orchards (issue 15, item 1): the exact disparity agrees with
// the rendered cloud, a matcher recovers it on the textured surfaces, the
// misaligned rig's calibration rectifies it onto its truth, and the folder
// `synth orchard --stereo` writes opens as a stereo frame.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>
#include <vector>

#include "../../cli_run.h"
#include "../../test_temp.h"
#include "framework/errors.h"
#include "io/cloud_io.h"
#include "io/disparity_io.h"
#include "stereo/stereo_calibration.h"
#include "stereo/stereo_files.h"
#include "synth/sensor_presets.h"
#include "synth/stereo_orchard.h"

using namespace orchard;
using namespace orchard::stereo;

namespace {

// A quarter-size ideal ZED: the ZED's field of view, no depth artefacts, so
// the scene's cloud is the exact surface.
OrchardSceneOptions smallScene(std::uint64_t seed) {
  OrchardSceneOptions o;
  o.seed = seed;
  o.camera = withoutArtefacts(sensorPreset("zed").camera);
  o.camera.width = 480;
  o.camera.height = 270;
  return o;
}

bool solid(std::uint8_t label) {
  const auto l = static_cast<SynthLabel>(label);
  return l == SynthLabel::Ground || l == SynthLabel::Trunk || l == SynthLabel::Branch || l == SynthLabel::Obstacle;
}

struct MatchScore {
  int pixels = 0;
  double bad2 = 0;       // share of pixels off by more than 2 px
  double medianErr = 0;  // px
};

// SGBM as a user sets it up (OpenCV's documented P1 = 8 c w^2, P2 = 32 c w^2).
cv::Mat sgbm(const cv::Mat& left, const cv::Mat& right) {
  const int w = 5;
  auto m = cv::StereoSGBM::create(0, 64, w, 8 * 3 * w * w, 32 * 3 * w * w, 1, 0, 10, 100, 2,
                                  cv::StereoSGBM::MODE_SGBM);
  cv::Mat raw, d;
  m->compute(left, right, raw);
  raw.convertTo(d, CV_32F, 1.0 / 16);
  return d;
}

// Against the truth on the pixels both cameras see (the right image's truth
// at u - d agrees) on solid, textured surfaces within `maxDepth`, away from
// the left border the matcher cannot search.
MatchScore score(const cv::Mat& est, const StereoOrchardFrame& f, const cv::Mat& labels, double maxDepth) {
  std::vector<double> err;
  int bad = 0;
  for (int v = 0; v < est.rows; ++v)
    for (int u = 64; u < est.cols; ++u) {
      const float d = f.disparity.at<float>(v, u), z = f.depth.at<float>(v, u);
      if (!(d > 0) || !(z <= maxDepth) || !solid(labels.at<std::uint8_t>(v, u))) continue;
      const int ur = static_cast<int>(std::lround(u - d));
      if (ur < 0 || std::abs(f.rightDisparity.at<float>(v, ur) - d) > 1) continue;  // occluded
      const float e = est.at<float>(v, u);
      const double diff = e > 0 ? std::abs(e - d) : 1e9;
      err.push_back(diff);
      bad += diff > 2;
    }
  MatchScore s;
  s.pixels = static_cast<int>(err.size());
  if (err.empty()) return s;
  s.bad2 = static_cast<double>(bad) / err.size();
  std::nth_element(err.begin(), err.begin() + err.size() / 2, err.end());
  s.medianErr = err[err.size() / 2];
  return s;
}

cv::Mat labelImage(const StereoOrchardFrame& f) { return f.labels; }

}  // namespace

TEST(StereoOrchard, ExactDisparityReprojectsToTheRenderedCloud) {
  const auto dir = orchard::testing::scratchDir("StereoOrchardReproject");
  const StereoOrchardFrame f = renderStereoOrchard(smallScene(3), StereoRig::zed());
  writeStereoOrchard(f, dir.string());
  // Through the files, as a user's chain would read them.
  const StereoCalibration calib = readStereoCalibration((dir / "calib.yml").string());
  EXPECT_FALSE(calib.needsRectification);
  EXPECT_NEAR(calib.baseline, 0.12, 1e-12);
  const cv::Mat disparity = readDisparity((dir / "left_disp.pfm").string());
  const PointCloud cloud = disparityToCloud(disparity, f.left, calib);
  ASSERT_EQ(cloud.size(), f.scene.cloud.size());
  int compared = 0;
  double worstNear = 0, worstScaled = 0;  // m within 5 m; m / (range / 5 m)^2 beyond
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    // Where both saw the same solid surface (leaves and grass differ: the
    // images' are voxels, the cloud's per-ray draws).
    if (!solid(f.scene.labels[i]) || f.labels.at<std::uint8_t>(static_cast<int>(i)) != f.scene.labels[i]) continue;
    const Eigen::Vector3f a = cloud.points[i], b = f.scene.cloud.points[i];
    if (!a.allFinite() || !b.allFinite()) continue;
    const double range = b.norm(), e = (a - b).norm();
    if (range <= 5) worstNear = std::max(worstNear, e);
    else worstScaled = std::max(worstScaled, e / ((range / 5) * (range / 5)));
    ++compared;
  }
  EXPECT_GT(compared, static_cast<int>(cloud.size() / 2));
  EXPECT_LE(worstNear, 1e-3);
  EXPECT_LE(worstScaled, 1e-3);
}

TEST(StereoOrchard, SgbmRecoversTheExactDisparityOnTexturedSurfaces) {
  const StereoOrchardFrame f = renderStereoOrchard(smallScene(4), StereoRig::zed());
  const MatchScore s = score(sgbm(f.left, f.right), f, labelImage(f), 10.0);
  RecordProperty("bad2", std::to_string(s.bad2));
  RecordProperty("median", std::to_string(s.medianErr));
  ASSERT_GT(s.pixels, 20000);
  EXPECT_LE(s.bad2, 0.10);
  EXPECT_LE(s.medianErr, 0.5);
  // The trunks themselves (bark texture) match as well.
  cv::Mat trunkOnly = labelImage(f).clone();
  trunkOnly.setTo(0, f.trunkMask == 0);
  const MatchScore t = score(sgbm(f.left, f.right), f, trunkOnly, 10.0);
  ASSERT_GT(t.pixels, 500);
  EXPECT_LE(t.bad2, 0.15);
}

TEST(StereoOrchard, MisalignedRigRectifiesOntoItsTruth) {
  const auto dir = orchard::testing::scratchDir("StereoOrchardRectify");
  const StereoOrchardFrame f = renderStereoOrchard(smallScene(5), StereoRig::homeBuilt());
  writeStereoOrchard(f, dir.string());
  const StereoCalibration calib = readStereoCalibration((dir / "calib.yml").string());
  ASSERT_TRUE(calib.needsRectification);
  const Rectification r = rectificationFor(calib, f.left.size());
  EXPECT_NEAR(r.focal, f.focal, 1e-9);
  EXPECT_NEAR(r.cx, f.cx, 1e-9);
  EXPECT_NEAR(r.cy, f.cy, 1e-9);
  EXPECT_NEAR(r.baseline, f.rectBaseline, 1e-9);
  EXPECT_NEAR(f.rectBaseline, 0.20, 0.001);
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) EXPECT_NEAR(r.R1.at<double>(i, j), f.R1(i, j), 1e-12);
  cv::Mat left, right;
  rectifyPair(r, f.left, f.right, left, right);
  const cv::Mat labels = labelImage(f);  // already on the rectified grid
  const MatchScore rectified = score(sgbm(left, right), f, labels, 10.0);
  const MatchScore raw = score(sgbm(f.left, f.right), f, labels, 10.0);
  RecordProperty("bad2_rectified", std::to_string(rectified.bad2));
  RecordProperty("bad2_raw", std::to_string(raw.bad2));
  RecordProperty("median_rectified", std::to_string(rectified.medianErr));
  ASSERT_GT(rectified.pixels, 20000);
  // The same 20 cm baseline built perfectly (no rectification needed): the
  // misaligned pair, rectified, must match about as well; what it loses is
  // the resampling (seen: bad 2 px 0.089 against 0.065, median 0.49 px
  // against 0.46 px).
  StereoRig aligned;
  aligned.baseline = StereoRig::homeBuilt().baseline;
  const StereoOrchardFrame g = renderStereoOrchard(smallScene(5), aligned);
  const MatchScore ideal = score(sgbm(g.left, g.right), g, labelImage(g), 10.0);
  EXPECT_LE(rectified.bad2, ideal.bad2 + 0.04);
  EXPECT_LE(rectified.medianErr, ideal.medianErr + 0.1);
  EXPECT_GT(raw.bad2, rectified.bad2 + 0.05) << "the misalignment is large enough to need the rectification";
}

TEST(StereoOrchard, SameOptionsSameImagesAndTheScenesOwnCloud) {
  const OrchardSceneOptions o = smallScene(6);
  const StereoOrchardFrame a = renderStereoOrchard(o, StereoRig::zed());
  const StereoOrchardFrame b = renderStereoOrchard(o, StereoRig::zed());
  EXPECT_EQ(cv::norm(a.left, b.left, cv::NORM_INF), 0);
  EXPECT_EQ(cv::norm(a.right, b.right, cv::NORM_INF), 0);
  cv::Mat da = a.disparity.clone(), db = b.disparity.clone();
  cv::patchNaNs(da, -1);
  cv::patchNaNs(db, -1);
  EXPECT_EQ(cv::norm(da, db, cv::NORM_INF), 0);
  const SyntheticFrame plain = renderOrchard(o);
  ASSERT_EQ(plain.cloud.size(), a.scene.cloud.size());
  for (std::size_t i = 0; i < plain.cloud.size(); i += 97) {
    const Eigen::Vector3f p = plain.cloud.points[i], q = a.scene.cloud.points[i];
    EXPECT_TRUE((p.array() == q.array()).all() || (!p.allFinite() && !q.allFinite())) << i;
  }
  // The two views differ (parallax), and each is textured, not flat.
  EXPECT_GT(cv::norm(a.left, a.right, cv::NORM_L1) / a.left.total(), 5.0);
  cv::Mat grey, lap;
  cv::cvtColor(a.left, grey, cv::COLOR_BGR2GRAY);
  cv::Laplacian(grey, lap, CV_32F);
  cv::Scalar mean, sd;
  cv::meanStdDev(lap, mean, sd);
  EXPECT_GT(sd[0], 5.0);
  EXPECT_THROW(
      {
        StereoRig bad;
        bad.baseline = 0;
        renderStereoOrchard(o, bad);
      },
      ParamError);
}

#ifdef ORCHARD_CLI
TEST(StereoOrchard, SynthOrchardStereoWritesAFrameTheStereoReaderOpens) {
  const auto dir = orchard::testing::scratchDir("StereoOrchardCli");
  const auto pair = dir / "pair";
  const orchard::testing::CliRun run = orchard::testing::runCli(
      ORCHARD_CLI, "synth orchard --seed 9 --width 320 --height-px 180 --stereo-rig home-built --out " +
                       (dir / "scene.pcd").string() + " --stereo " + pair.string());
  ASSERT_EQ(run.status, 0) << run.output;
  EXPECT_NE(run.output.find("stereo pair"), std::string::npos) << run.output;
  const StereoFiles files = findStereoFiles((pair / "left.png").string());
  EXPECT_EQ(files.layout, StereoLayout::LeftRight);
  EXPECT_EQ(std::filesystem::path(files.right).filename(), "right.png");
  EXPECT_EQ(std::filesystem::path(files.calibration).filename(), "calib.yml");
  EXPECT_EQ(std::filesystem::path(files.leftMask).filename(), "left_mask.png");
  EXPECT_EQ(std::filesystem::path(files.leftDisparity).filename(), "left_disp.pfm");
  EXPECT_EQ(std::filesystem::path(files.rightDisparity).filename(), "right_disp.pfm");
  EXPECT_TRUE(std::filesystem::is_regular_file(pair / "left_depth.pfm"));
  EXPECT_TRUE(std::filesystem::is_regular_file(pair / "left.truth.json"));
  EXPECT_TRUE(readStereoCalibration(files.calibration).needsRectification);
  // By hand, the chain to the trunk pipeline: the whole disparity as points.
  const orchard::testing::CliRun points = orchard::testing::runCli(
      ORCHARD_CLI, "stereo run " + (pair / "left.png").string() + " --full --matcher sgbm --points-out " +
                       (dir / "points.pcd").string());
  ASSERT_EQ(points.status, 0) << points.output;
  const PointCloud cloud = loadCloud((dir / "points.pcd").string());
  EXPECT_EQ(cloud.width, 320u);
  EXPECT_EQ(cloud.height, 180u);
  EXPECT_GT(cloud.countFinite(), cloud.size() / 2);
  // Without a calibration there are no points to write: said, naming the file.
  const auto bare = dir / "bare";
  std::filesystem::create_directories(bare);
  for (const char* name : {"left.png", "right.png"})
    std::filesystem::copy_file(pair / name, bare / name, std::filesystem::copy_options::overwrite_existing);
  const orchard::testing::CliRun none = orchard::testing::runCli(
      ORCHARD_CLI, "stereo run " + (bare / "left.png").string() + " --full --matcher sgbm --points-out " +
                       (bare / "points.pcd").string());
  EXPECT_NE(none.status, 0);
  EXPECT_NE(none.output.find("calibration"), std::string::npos) << none.output;
  EXPECT_NE(none.output.find("points.pcd"), std::string::npos) << none.output;
  // A bad rig name is refused, naming the key.
  const orchard::testing::CliRun bad = orchard::testing::runCli(
      ORCHARD_CLI, "synth orchard --stereo-rig nope --out " + (dir / "x.pcd").string() + " --stereo " +
                       (dir / "p2").string());
  EXPECT_NE(bad.status, 0);
  EXPECT_NE(bad.output.find("stereo"), std::string::npos) << bad.output;
}
#endif
