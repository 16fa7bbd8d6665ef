// A scan that is not one sensor's view is recognised as such, and seen from a
// pose it becomes a frame whose carried-over tree map the trunk pipeline's
// detections match: the ground frame of the view is the one the pipeline
// reports in.
#include <gtest/gtest.h>

#include "core/cloud_forms.h"

#include <cmath>
#include <iostream>
#include <map>
#include <random>

#include "framework/rng.h"
#include "synth/orchard_scene.h"
#include "synth/reobserve_frame.h"
#include "synth/sensor_presets.h"
#include "synth/viewpoint_check.h"
#include "trunks/trunk_batch.h"
#include "trunks/trunk_eval.h"
#include "trunks/trunk_pipeline.h"

using namespace orchard;

namespace {

constexpr double kPi = 3.14159265358979323846;

OrchardSceneOptions plotScene() {
  OrchardSceneOptions o;
  o.layout = orchardLayout("plum-winter");
  o.seed = 3;
  o.slopeDeg = 0;  // the world frame is the first view's ground frame
  o.grassPatches = 0;
  o.obstacles = 0;
  o.extendRows = false;  // the same trees whatever the heading
  o.rows = 6;
  o.treesPerRow = 10;
  o.camera.width = 640;
  o.camera.height = 360;
  o.camera = withoutArtefacts(o.camera);
  return o;
}

// A "plot scan": ideal views from four headings and two heights merged in
// the world frame (the ground frame of a camera at the origin facing +x),
// thinned to a quarter, as a laser scan merged from several stations.
PointCloud plotScan(const OrchardSceneOptions& base, double keep = 0.25) {
  PointCloud world;
  Rng thin(5);
  for (double h : {1.5, 3.0})
    for (double yaw : {-40.0, 40.0, 140.0, 220.0}) {
      OrchardSceneOptions o = base;
      o.cameraHeight = h;
      o.cameraYawDeg = yaw;
      o.cameraPitchDeg = 15;
      const SyntheticFrame f = renderOrchard(o);
      const Eigen::Matrix3d rz = Eigen::AngleAxisd(yaw * kPi / 180, Eigen::Vector3d::UnitZ()).toRotationMatrix();
      for (const auto& p : f.cloud.points)
        if (p.allFinite() && thin.uniform() < keep)
          world.points.push_back((rz * (f.sensorToGround * p.cast<double>())).cast<float>());
    }
  world.setUnorganized();
  return world;
}

}  // namespace

TEST(ViewpointCheck, OneSensorsViewPassesInEveryFormAndAPlotScanDoesNot) {
  for (const std::string layout : {"plum-winter", "almond-spring"}) {
    OrchardSceneOptions o;
    o.layout = orchardLayout(layout);
    o.seed = 17;  // a seed nothing was tuned on
    o.camera.width = 640;
    o.camera.height = 360;
    const SyntheticFrame f = renderOrchard(o);
    for (const auto& [form, cloud] : std::vector<std::pair<std::string, PointCloud>>{
             {"organized", f.cloud}, {"shuffled", test::shuffledPoints(f.cloud, 4, false)}, {"voxel 2 cm", test::voxelAveraged(f.cloud, 0.02)}}) {
      const ViewpointCheck c = checkViewpoint(cloud);
      std::cout << layout << " " << form << ": behind " << c.behindFraction << ", nearest " << c.nearestRange << " m\n";
      EXPECT_TRUE(c.singleView) << layout << " " << form << ": " << c.reason;
    }
    // The same view in optical axes (z forward) is one view too.
    o.camera.opticalFrame = true;
    EXPECT_TRUE(checkViewpoint(renderOrchard(o).cloud).singleView);
  }
  const PointCloud plot = plotScan(plotScene());
  const ViewpointCheck inside = checkViewpoint(plot);
  std::cout << "plot scan from inside: behind " << inside.behindFraction << "\n";
  EXPECT_FALSE(inside.singleView);
  EXPECT_NE(inside.reason.find("behind other points"), std::string::npos) << inside.reason;
  // The same scan in map coordinates (ground at 49 m, as the TreeLS plot).
  PointCloud map = plot;
  for (auto& p : map.points) p += Eigen::Vector3f(3, 4, 49);
  const ViewpointCheck far = checkViewpoint(map);
  EXPECT_FALSE(far.singleView);
  EXPECT_NE(far.reason.find("map or plot frame"), std::string::npos) << far.reason;
}

TEST(ReobserveFrame, TheCarriedTreeMapIsWhereThePipelineFindsTheTrunks) {
  const OrchardSceneOptions base = plotScene();
  const PointCloud world = plotScan(base, 0.6);
  FrameTruth map = renderOrchard(base).truth;  // ground frame of the origin view = the world frame
  for (auto& t : map.trunks) t.visible = true;  // a forester's inventory: every tree
  SensorPose pose;
  pose.x = 1.5;
  pose.y = 0.4;
  pose.yawDeg = 12;
  pose.pitchDeg = 10;
  pose.z = groundHeightAt(world, pose.x, pose.y) + 1.0;
  EXPECT_NEAR(pose.z, 1.0, 0.05) << "the ground is at z = 0";
  VirtualCamera cam = sensorPreset("zed").camera;
  cam.width = 640;
  cam.height = 360;
  const ReobservedFrame f = reobserveFrame(world, map, pose, cam, 1);
  ASSERT_TRUE(f.truth);
  EXPECT_TRUE(checkViewpoint(f.cloud).singleView) << checkViewpoint(f.cloud).reason;
  // Only the trees in the view are carried, each in front of the sensor.
  ASSERT_GT(f.truth->trunks.size(), 4u);
  EXPECT_LT(f.truth->trunks.size(), map.trunks.size());
  for (const auto& t : f.truth->trunks) EXPECT_GT(t.x, 0);

  trunks::TrunkFrame frame;
  frame.setCloud(std::make_shared<const PointCloud>(f.cloud));
  trunks::trunkPipeline().run(trunks::trunkPipeline().defaultParams(), frame);
  const auto detected = trunks::acceptedTrunks(frame);
  const TrunkEvaluation e = evaluateTrunks(detected, *f.truth);
  const BandCounts& total = e.bands.back();
  std::cout << total.matchedTruths << " of " << total.truths << " visible trees found, " << total.detections
            << " detections, error " << e.errorMean() << " m\n";
  // How many trees a re-observed plot scan gives the detector is the issue of
  // clouds sparser than the pixels; what is tested here is that what it finds
  // lies on the carried map.
  // 9 of 11 since the sampling model (sampling_density.h); 4 before.
  ASSERT_GE(total.matchedTruths, 6);
  for (int band = 0; band < 2; ++band)
    EXPECT_EQ(e.bands[band].truePositives, e.bands[band].detections) << "every detection within 10 m is on a carried tree";
  // Beyond 10 m, on a carried tree or within 1 m of one (the far field's
  // position error; one at 15 m lies 0.57 m from its tree).
  for (const auto& d : detected) {
    double nearest = 1e9;
    for (const auto& t : f.truth->trunks) nearest = std::min(nearest, std::hypot(d.x - t.x, d.y - t.y));
    EXPECT_LT(nearest, 1.0) << d.x << ", " << d.y;
  }
  EXPECT_LT(e.errorMean(), 0.3) << "the detector's own error on such views is 0.15-0.2 m";

  // The heading the other way round puts the map where nothing is found: the
  // test sees a wrong convention.
  SensorPose mirrored = pose;
  mirrored.yawDeg = -pose.yawDeg;
  FrameTruth wrong = *reobserveFrame(world, map, mirrored, cam, 1).truth;
  EXPECT_LT(evaluateTrunks(detected, wrong).errors.size(), e.errors.size());
}

TEST(ReobserveFrame, TrunksOutsideTheViewAreLeftOutAndHiddenOnesAreNotAskedFor) {
  PointCloud ground;  // flat ground, 0.1 m grid, 20 x 20 m
  for (double x = -10; x <= 10; x += 0.1)
    for (double y = -10; y <= 10; y += 0.1) ground.points.emplace_back(x, y, 0);
  ground.setUnorganized();
  FrameTruth map;
  map.trunks = {{5, 0, 0.3, true}, {-5, 0, 0.3, true}, {0, 6, 0.3, true}};  // ahead, behind, beside
  SensorPose pose;
  pose.z = 1;
  const ReobservedFrame f = reobserveFrame(ground, map, pose, withoutArtefacts(sensorPreset("zed").camera), 1);
  ASSERT_TRUE(f.truth);
  ASSERT_EQ(f.truth->trunks.size(), 1u) << "behind and beside a 90 degree camera are out of view";
  EXPECT_NEAR(f.truth->trunks[0].x, 5, 1e-9);
  EXPECT_FALSE(f.truth->trunks[0].visible) << "no trunk points were scanned there: nothing to see";
  EXPECT_FALSE(reobserveFrame(ground, std::nullopt, pose, sensorPreset("zed").camera, 1).truth);
}

TEST(SensorPresets, EachIsAValidCameraAndUnknownIdsAreNamed) {
  ASSERT_GE(sensorPresets().size(), 3u);
  EXPECT_EQ(sensorPresets().front().id, "zed");
  EXPECT_EQ(sensorPreset("d435").camera.width, 848);
  EXPECT_EQ(sensorPreset("azure-kinect-nfov").camera.height, 576);
  try {
    sensorPreset("kinect-v9");
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("kinect-v9"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("zed"), std::string::npos);
  }
}
