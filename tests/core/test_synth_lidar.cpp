// The spinning LiDAR preset (vlp16): its rays are its beams and azimuth
// steps, its noise is flat with range, a full turn sees the trees behind it,
// and re-observing a cloud with it keeps its grid and its beams.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <set>
#include <string>
#include <vector>

#include "framework/errors.h"
#include "synth/orchard_scene.h"
#include "synth/sensor_presets.h"

using namespace orchard;

namespace {

constexpr double kPi = 3.14159265358979323846;

OrchardSceneOptions lidarScene(std::uint64_t seed) {
  OrchardSceneOptions o;
  o.layout = orchardLayout("plum-winter");
  o.seed = seed;
  o.camera = sensorPreset("vlp16").camera;
  o.camera.maxRange = 30;  // the nearer orchard is what the tests look at
  o.cameraPitchDeg = 0;    // mounted level
  o.slopeDeg = 0;
  return o;
}

double median(std::vector<double> v) {
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
}

double wrapDeg(double a) { return a - 360 * std::floor((a + 180) / 360); }

}  // namespace

TEST(SynthLidar, RowsAreTheBeamsAndColumnsTheAzimuthSteps) {
  OrchardSceneOptions o = lidarScene(4);
  o.camera = withoutArtefacts(o.camera);
  const SyntheticFrame f = renderOrchard(o);
  ASSERT_EQ(f.cloud.width, 1800u);
  ASSERT_EQ(f.cloud.height, 16u);
  std::set<int> sectors;  // 10-degree sectors with a return
  std::size_t checked = 0;
  for (std::uint32_t v = 0; v < f.cloud.height; ++v) {
    for (std::uint32_t u = 0; u < f.cloud.width; ++u) {
      const Eigen::Vector3f& p = f.cloud.points[v * f.cloud.width + u];
      if (!p.allFinite()) continue;
      const double el = std::atan2(p.z(), std::hypot(p.x(), p.y())) * 180 / kPi;
      const double az = std::atan2(p.y(), p.x()) * 180 / kPi;
      // Row 0 is the highest beam, +15 degrees; 2 degrees apart.
      ASSERT_NEAR(el, 15.0 - 2.0 * v, 1e-3) << "row " << v;
      // Column 0 starts behind the sensor on its left; 0.2 degree steps.
      ASSERT_NEAR(wrapDeg(az - (180 - (u + 0.5) * 0.2)), 0, 1e-3) << "column " << u;
      sectors.insert(static_cast<int>(std::floor((az + 180) / 10)));
      ++checked;
    }
  }
  EXPECT_GT(checked, 10000u);
  EXPECT_EQ(sectors.size(), 36u) << "the ground is met all round";
}

TEST(SynthLidar, NoiseIsFlatWithRange) {
  OrchardSceneOptions o = lidarScene(5);
  o.camera = withoutArtefacts(o.camera);
  const SyntheticFrame clean = renderOrchard(o);
  o.camera.noiseFloor = 0.015;
  const SyntheticFrame noisy = renderOrchard(o);
  std::vector<double> nearRes, farRes;
  for (std::size_t i = 0; i < clean.cloud.size(); ++i) {
    const Eigen::Vector3f &a = clean.cloud.points[i], &b = noisy.cloud.points[i];
    if (!a.allFinite() || !b.allFinite()) continue;
    const double r = a.norm(), res = std::abs(b.norm() - r);
    if (r < 6) nearRes.push_back(res);
    if (r > 12) farRes.push_back(res);
  }
  ASSERT_GT(nearRes.size(), 1000u);
  ASSERT_GT(farRes.size(), 1000u);
  // Median |N(0, 0.015)| = 0.0101 m at any range (a camera's grows with r^2).
  EXPECT_NEAR(median(nearRes), 0.674 * 0.015, 0.0015);
  EXPECT_NEAR(median(farRes), 0.674 * 0.015, 0.0015);
}

TEST(SynthLidar, AFullTurnSeesTheTreesBehindIt) {
  const SyntheticFrame f = renderOrchard(lidarScene(6));
  int quadrant[4] = {0, 0, 0, 0};
  for (const TrunkTruth& t : f.truth.trunks) {
    if (!t.visible || std::hypot(t.x, t.y) > 12) continue;
    const double b = std::atan2(t.y, t.x) * 180 / kPi;
    ++quadrant[static_cast<int>(std::floor((b + 180) / 90)) % 4];
  }
  for (int q = 0; q < 4; ++q) EXPECT_GE(quadrant[q], 2) << "quadrant " << q << " (from behind, clockwise)";
}

TEST(SynthLidar, OnlyASpinningSensorMayTurnFully) {
  // The scene's options are refused by one error naming the key.
  const auto refusedNaming = [](const OrchardSceneOptions& o, const std::string& key) {
    try {
      renderOrchard(o);
    } catch (const Error& e) {
      return std::string(e.what()).find(key) != std::string::npos;
    }
    return false;
  };
  OrchardSceneOptions o = lidarScene(1);
  o.camera.spinning = false;
  EXPECT_TRUE(refusedNaming(o, "camera.hfovDeg")) << "a 360 degree pinhole";
  o.camera.spinning = true;
  o.camera.beamHighDeg = -20;  // below the lowest beam
  EXPECT_TRUE(refusedNaming(o, "camera.beamHighDeg")) << "beams upside down";
}

// Re-observing the LiDAR's own orchard (ideal, dense enough: the rendered
// cloud of a fine pinhole) with the LiDAR keeps its grid and puts each kept
// point on a beam.
TEST(SynthLidar, ReobservationKeepsTheGridAndPutsEachPointOnABeam) {
  OrchardSceneOptions o;
  o.layout = orchardLayout("plum-winter");
  o.seed = 8;
  o.camera = withoutArtefacts(o.camera);
  o.camera.width = 1280;
  o.camera.height = 720;
  o.cameraPitchDeg = 10;
  const SyntheticFrame world = renderOrchard(o);
  // The scene's cloud in its ground frame, as a map; the LiDAR 1 m up at its
  // origin, level.
  PointCloud map;
  for (const auto& p : world.cloud.points)
    if (p.allFinite()) map.points.push_back((world.sensorToGround * p.cast<double>()).cast<float>());
  map.width = static_cast<std::uint32_t>(map.points.size());
  map.height = 1;
  const VirtualCamera cam = withoutArtefacts(sensorPreset("vlp16").camera);
  const PointCloud seen = reobserveCloud(map, SensorPose{0, 0, 1.0, 0, 0}, cam, 1);
  ASSERT_EQ(seen.width, 1800u);
  ASSERT_EQ(seen.height, 16u);
  std::size_t kept = 0;
  for (std::uint32_t v = 0; v < seen.height; ++v) {
    for (std::uint32_t u = 0; u < seen.width; ++u) {
      const Eigen::Vector3f& p = seen.points[v * seen.width + u];
      if (!p.allFinite()) continue;
      const double el = std::atan2(p.z(), std::hypot(p.x(), p.y())) * 180 / kPi;
      const double az = std::atan2(p.y(), p.x()) * 180 / kPi;
      // The point kept is a scan point within the beam's cell: half an
      // azimuth step from the beam's elevation and its column's azimuth.
      ASSERT_NEAR(el, 15.0 - 2.0 * v, 0.1 + 1e-6) << "row " << v;
      ASSERT_NEAR(wrapDeg(az - (180 - (u + 0.5) * 0.2)), 0, 0.1 + 1e-6) << "column " << u;
      ++kept;
    }
  }
  // The map is the camera's view (about 90 degrees ahead): the lower beams
  // meet its ground there.
  EXPECT_GT(kept, 1000u);
}
