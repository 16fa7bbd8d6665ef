// The TreeLS pine plot's tree map, derived from the scan by the breast-height
// slice, and re-observations of the plot from ten poses scored against it
// (the trunk pipeline with its defaults, as a user would run it).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <iostream>
#include <vector>

#include "forestry/stem_map.h"
#include "framework/rng.h"
#include "io/cloud_io.h"
#include "realdata.h"
#include "synth/reobserve_frame.h"
#include "synth/sensor_presets.h"
#include "trunks/trunk_batch.h"
#include "trunks/trunk_eval.h"
#include "trunks/trunk_pipeline.h"

using namespace orchard;

TEST(RealDataStemMap, ThePinePlotsStemsAreFoundWithPlausibleDiameters) {
  ORCHARD_REQUIRE_DATA(dir, "treels-tls-pine");
  const PointCloud scan = loadCloud(dir + "/pine_plot.pcd");
  const forestry::StemMap map = forestry::mapStems(scan);
  std::cout << map.stems.size() << " stems of " << map.sections << " sections (" << map.rejected << " without a circle), "
            << map.slicePoints << " slice points\n";
  for (const auto& s : map.stems)
    std::cout << std::fixed << std::setprecision(2) << "  x " << s.x << " y " << s.y << " d " << s.diameter << " m, "
              << s.octants << "/8 sides, rms " << std::setprecision(3) << s.rms << " m, " << s.points << " points\n";
  // The README's top view of the 50.5-51.5 m slice shows about 20 stem rings.
  EXPECT_GE(map.stems.size(), 15u);
  EXPECT_LE(map.stems.size(), 30u);
  for (const auto& s : map.stems) {
    EXPECT_GT(s.diameter, 0.08) << s.x << ", " << s.y;  // a plantation pine at breast height
    EXPECT_LT(s.diameter, 0.6) << s.x << ", " << s.y;
    EXPECT_LT(s.rms, 0.03) << "bark on a circle";
    EXPECT_GT(s.x, -0.5);
    EXPECT_LT(s.x, 10.5);
    for (const auto& t : map.stems) {
      if (&t == &s) continue;
      EXPECT_GT(std::hypot(t.x - s.x, t.y - s.y), 0.4) << "one stem, one entry";
    }
  }
  EXPECT_GE(map.stems.size() * 10, static_cast<std::size_t>(map.sections) * 7) << "most sections are stems";
}

namespace {

struct Pose {
  double x, y, yaw, height, pitch;
};

// Each pose's re-observation run through the trunk pipeline with its
// defaults and scored against the carried map; a line per pose, the total.
TrunkEvaluation scoreReobservations(const PointCloud& scan, const FrameTruth& map, const std::vector<Pose>& poses,
                                    const VirtualCamera& cam, int minVisible) {
  TrunkEvaluation total;
  for (const Pose& p : poses) {
    SensorPose pose{p.x, p.y, groundHeightAt(scan, std::clamp(p.x, 0.5, 9.5), std::clamp(p.y, 0.5, 9.5)) + p.height, p.yaw,
                    p.pitch};
    const ReobservedFrame f = reobserveFrame(scan, map, pose, cam, 1);
    EXPECT_TRUE(f.truth);
    if (!f.truth) continue;
    int visible = 0;
    for (const auto& t : f.truth->trunks) visible += t.visible;
    EXPECT_GE(visible, minVisible) << "pose " << p.x << ", " << p.y << " looks into the plot";
    trunks::TrunkFrame frame;
    frame.setCloud(std::make_shared<const PointCloud>(f.cloud));
    trunks::trunkPipeline().run(trunks::trunkPipeline().defaultParams(), frame);
    const TrunkEvaluation e = evaluateTrunks(trunks::acceptedTrunks(frame), *f.truth);
    std::cout << "pose " << p.x << "," << p.y << " yaw " << p.yaw << ": ";
    for (const auto& b : e.bands)
      std::cout << b.name << " " << b.matchedTruths << "/" << b.truths << " (" << b.truePositives << "/" << b.detections
                << ")  ";
    std::cout << "\n";
    total.accumulate(e);
  }
  return total;
}

// Table II's figures over a set of views: enough trees seen near the sensor
// (0-5 m, 5-10 m), and the floors of the precisions and the near recall.
void expectFigures(const TrunkEvaluation& total, int nearTrees, int midTrees, double nearPrecision,
                   double midPrecision, double nearRecall) {
  ASSERT_GE(total.bands.size(), 3u);
  EXPECT_GE(total.bands[0].truths, nearTrees) << "the views see trees near the sensor";
  EXPECT_GE(total.bands[1].truths, midTrees);
  EXPECT_GE(total.bands[0].precision(), nearPrecision);
  EXPECT_GE(total.bands[1].precision(), midPrecision);
  EXPECT_GE(total.bands[0].recall(), nearRecall);
}

}  // namespace

// Ten poses at the plot's edges and inside it, heights 1.0-1.6 m, pitches
// 5-15 degrees, each facing into the plot: the Table II figures over all.
TEST(RealDataStemMap, ReObservationsOfThePlotCarryItsTreeMapAndAreScored) {
  ORCHARD_REQUIRE_DATA(dir, "treels-tls-pine");
  const PointCloud scan = loadCloud(dir + "/pine_plot.pcd");
  const FrameTruth map = forestry::stemMapTruth(forestry::mapStems(scan), "pine_plot.pcd");
  const std::vector<Pose> poses = {{-1, 5, 0, 1.2, 10},   {11, 5, 180, 1.5, 10}, {5, -1, 90, 1.0, 5},
                                   {5, 11, -90, 1.2, 15}, {-1, -1, 45, 1.5, 10}, {11, 11, -135, 1.2, 5},
                                   {2, 5, 0, 1.0, 10},    {5, 2, 90, 1.5, 15},   {8, 5, 180, 1.2, 10},
                                   {5, 5, 30, 1.6, 10}};
  const TrunkEvaluation total = scoreReobservations(scan, map, poses, sensorPreset("zed").camera, 2);
  std::cout << evaluationMarkdown(total, "Pine plot, 10 re-observations (ZED model), derived tree map");
  // The carried map: the views see the plot's trees near the sensor (23
  // visible at 0-5 m and 50 at 5-10 m today). These views hold 8,000-19,000
  // points of a 114,000-point scan, far sparser than a camera's pixels.
  // Precision 0.82 and 0.75 today: the shrubs and regrowth under 1.2 m that
  // fill the trunk zone were every false positive within 5 m (0.55 without
  // trunk_rise). Recall within 5 m 0.61: the ground bends, and following it
  // (terrain.h) brought back the trunks nearer and farther than the plane's
  // ring (0.52 on the plane).
  expectFigures(total, 15, 30, 0.75, 0.70, 0.55);
}

// Thirty poses drawn at random (seeded, never tuned on): anywhere in and
// round the plot, facing its centre give or take 40 degrees, 0.9-1.7 m up,
// pitched 3-16 degrees down. The same figures as the ten, on views the
// defaults were not chosen by (0.74 / 0.41 within 5 m and 0.76 / 0.32 at
// 5-10 m today; 0.70 / 0.36 and 0.79 / 0.32 with the ground a plane).
TEST(RealDataStemMap, ThirtyRandomPosesNeverTunedOn) {
  ORCHARD_REQUIRE_DATA(dir, "treels-tls-pine");
  const PointCloud scan = loadCloud(dir + "/pine_plot.pcd");
  const FrameTruth map = forestry::stemMapTruth(forestry::mapStems(scan), "pine_plot.pcd");
  std::vector<Pose> poses;
  Rng rng(2026);
  for (int k = 0; k < 30; ++k) {
    const double x = rng.uniform(-1, 11), y = rng.uniform(-1, 11);
    const double yaw = std::atan2(5 - y, 5 - x) * 180 / M_PI + rng.uniform(-40, 40);
    const double height = rng.uniform(0.9, 1.7);
    poses.push_back({x, y, yaw, height, rng.uniform(3, 16)});
  }
  const TrunkEvaluation total = scoreReobservations(scan, map, poses, sensorPreset("zed").camera, 0);
  std::cout << evaluationMarkdown(total, "Pine plot, 30 random re-observations (ZED model), derived tree map");
  expectFigures(total, 40, 100, 0.70, 0.70, 0.35);
}

// A VLP-16 carried level through the plot and round its edges: a full turn,
// so the trees behind it are in its map too. Its lowest beam (-15 degrees)
// meets the ground 4-6 m out from 1.2-1.6 m, so it has no ground shadow to
// see nearer trunks by: the figures are printed beside the camera's, and what
// is asserted is the view and the carried map.
TEST(RealDataStemMap, ASpinningLidarSeesThePlotAllRound) {
  ORCHARD_REQUIRE_DATA(dir, "treels-tls-pine");
  const PointCloud scan = loadCloud(dir + "/pine_plot.pcd");
  const FrameTruth map = forestry::stemMapTruth(forestry::mapStems(scan), "pine_plot.pcd");
  const VirtualCamera cam = sensorPreset("vlp16").camera;
  const std::vector<Pose> poses = {{5, 5, 0, 1.2, 0},  {2, 5, 90, 1.5, 0},   {8, 5, 0, 1.2, 0},  {5, 2, 0, 1.0, 0},
                                   {5, 8, 45, 1.6, 0}, {-1, 5, 0, 1.2, 0},   {11, 5, 0, 1.5, 0}, {5, -1, 0, 1.2, 0},
                                   {5, 11, 0, 1.2, 0}, {-1, -1, 0, 1.5, 0}};
  const TrunkEvaluation total = scoreReobservations(scan, map, poses, cam, 3);
  std::cout << evaluationMarkdown(total, "Pine plot, 10 re-observations (VLP-16 model, level), derived tree map");

  // From the plot's centre every tree of the map is in the view, behind the
  // sensor too; its cloud is the sensor's 16 x 1800 grid.
  SensorPose centre{5, 5, groundHeightAt(scan, 5, 5) + 1.2, 0, 0};
  const ReobservedFrame f = reobserveFrame(scan, map, centre, cam, 1);
  EXPECT_EQ(f.cloud.width, 1800u);
  EXPECT_EQ(f.cloud.height, 16u);
  ASSERT_TRUE(f.truth);
  EXPECT_EQ(f.truth->trunks.size(), map.trunks.size());
  int behind = 0;
  for (const auto& t : f.truth->trunks) behind += t.visible && t.x < 0;
  EXPECT_GE(behind, 2);
}
