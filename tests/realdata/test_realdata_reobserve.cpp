// The virtual sensor on a real terrestrial laser scan (TreeLS pine plot): a
// single view of it keeps what one sensor would see, so trunks cast shadows.
#include <gtest/gtest.h>

#include <cmath>

#include "io/cloud_io.h"
#include "realdata.h"
#include "synth/orchard_scene.h"
#include "synth/reobserve_frame.h"
#include "synth/sensor_presets.h"
#include "synth/viewpoint_check.h"

using namespace orchard;

namespace {

// Looking into the plot from its west edge, 1.2 m above the ground there.
SensorPose westPose() { return SensorPose{-1.0, 5.0, 50.5, 0.0, 10.0}; }

VirtualCamera idealCamera() {
  VirtualCamera c;
  c.width = 640;
  c.height = 360;
  return withoutArtefacts(c);
}

}  // namespace

TEST(RealDataReobserve, PinePlotViewKeepsOnlyVisibleScanPoints) {
  ORCHARD_REQUIRE_DATA(dir, "treels-tls-pine");
  const PointCloud world = loadCloud(dir + "/pine_plot.pcd");
  const VirtualCamera cam = idealCamera();
  const PointCloud seen = reobserveCloud(world, westPose(), cam, 1);
  const std::size_t n = seen.countFinite();
  EXPECT_GT(n, 2000u);

  // Every point seen is a point of the scan, moved into the sensor frame.
  const Eigen::Isometry3d toWorld = sensorToWorld(westPose(), cam.opticalFrame);
  std::size_t checked = 0, inFront = 0;
  for (const auto& p : seen.points) {
    if (!p.allFinite() || checked >= 300) continue;
    const Eigen::Vector3f w = (toWorld * p.cast<double>()).cast<float>();
    float best = 1e9f;
    for (const auto& q : world.points) best = std::min(best, (q - w).squaredNorm());
    EXPECT_LT(std::sqrt(best), 1e-3) << "seen point is not a scan point";
    inFront += p.x() > 0;
    ++checked;
  }
  EXPECT_EQ(inFront, checked);  // body frame: x forward

  // Occlusion: far fewer points are seen than lie in the camera's view, since
  // the trunks and crowns nearer the sensor hide what is behind them.
  std::size_t inView = 0;
  const Eigen::Isometry3d toSensor = toWorld.inverse();
  const double tanH = std::tan(cam.hfovDeg / 2 * M_PI / 180);
  const double tanV = tanH * cam.height / cam.width;
  for (const auto& q : world.points) {
    const Eigen::Vector3d s = toSensor * q.cast<double>();
    if (s.x() > 0.1 && s.norm() < cam.maxRange && std::fabs(s.y()) < tanH * s.x() && std::fabs(s.z()) < tanV * s.x())
      ++inView;
  }
  EXPECT_LT(n, inView / 2) << n << " seen of " << inView << " in view";
}

TEST(RealDataReobserve, SameSeedSameView) {
  ORCHARD_REQUIRE_DATA(dir, "treels-tls-pine");
  const PointCloud world = loadCloud(dir + "/pine_plot.pcd");
  VirtualCamera cam;
  cam.width = 320;
  cam.height = 180;
  const PointCloud a = reobserveCloud(world, westPose(), cam, 7);
  const PointCloud b = reobserveCloud(world, westPose(), cam, 7);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i)
    if (a.points[i].allFinite()) {
      EXPECT_EQ(a.points[i], b.points[i]);
    }
}

// The plot scan is recognised as a map, not a view (so the GUI offers "view
// it as a sensor"); its re-observed view is one sensor's; a single sensor's
// real frame (PCL's textured stereo table scene) passes.
TEST(RealDataReobserve, ThePlotScanIsAMapItsViewAndARealFrameAreViews) {
  ORCHARD_REQUIRE_DATA(dir, "treels-tls-pine");
  const PointCloud world = loadCloud(dir + "/pine_plot.pcd");
  const ViewpointCheck plot = checkViewpoint(world);
  EXPECT_FALSE(plot.singleView);
  EXPECT_NE(plot.reason.find("map or plot frame"), std::string::npos) << plot.reason;
  // The ground under the west edge, and the view from 1.2 m above it.
  SensorPose pose = westPose();
  pose.z = groundHeightAt(world, pose.x + 1.5, pose.y) + 1.2;  // the scan starts at x = 0
  EXPECT_GT(pose.z, 50.0);
  EXPECT_LT(pose.z, 51.8);
  const ViewpointCheck view = checkViewpoint(reobserveCloud(world, pose, idealCamera(), 1));
  EXPECT_TRUE(view.singleView) << view.reason;
  ORCHARD_REQUIRE_DATA(pcl, "pcl-testdata");
  EXPECT_TRUE(checkViewpoint(loadCloud(pcl + "/table_scene_mug_stereo_textured.pcd")).singleView);
}
