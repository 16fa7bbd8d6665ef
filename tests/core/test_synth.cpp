// Synthetic orchards and the virtual sensor (core/synth). Small cameras keep the
// suite fast; each test checks a property the detector's tests rely on.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include "framework/errors.h"
#include "framework/rng.h"
#include "synth/orchard_scene.h"
#include "synth/sensor_presets.h"

using namespace orchard;

namespace {

constexpr double kPi = 3.14159265358979323846;

OrchardSceneOptions scene(const std::string& layout, std::uint64_t seed, int width = 320,
                          int height = 180) {
  OrchardSceneOptions o;
  o.layout = orchardLayout(layout);
  o.seed = seed;
  o.camera.width = width;
  o.camera.height = height;
  return o;
}

VirtualCamera ideal(VirtualCamera c) { return withoutArtefacts(c); }

bool sameBits(const PointCloud& a, const PointCloud& b) {
  return a.size() == b.size() && a.width == b.width && a.height == b.height && a.rgb == b.rgb &&
         std::memcmp(a.points.data(), b.points.data(), a.size() * sizeof(Eigen::Vector3f)) == 0;
}

Eigen::Vector3d toGround(const SyntheticFrame& f, std::size_t i) {
  return f.sensorToGround * f.cloud.points[i].cast<double>();
}

bool isLabel(const SyntheticFrame& f, std::size_t i, SynthLabel l) {
  return f.labels[i] == static_cast<std::uint8_t>(l);
}

}  // namespace

TEST(SynthLayout, TableIPresetsAndNames) {
  const OrchardLayout plum = orchardLayout("plum-winter");
  EXPECT_DOUBLE_EQ(plum.rowWidth, 5);
  EXPECT_DOUBLE_EQ(plum.treeSpacing, 3);
  EXPECT_DOUBLE_EQ(plum.trunkDiameter, 0.5);
  EXPECT_FALSE(plum.leafy);
  const OrchardLayout walnut = orchardLayout("walnut-spring");
  EXPECT_DOUBLE_EQ(walnut.rowWidth, 4);
  EXPECT_DOUBLE_EQ(walnut.treeSpacing, 3.5);
  EXPECT_DOUBLE_EQ(walnut.trunkDiameter, 0.35);
  EXPECT_TRUE(walnut.leafy);
  const OrchardLayout almond = orchardLayout("almond-spring");
  EXPECT_DOUBLE_EQ(almond.rowWidth, 6);
  EXPECT_DOUBLE_EQ(almond.treeSpacing, 2.5);
  EXPECT_DOUBLE_EQ(almond.trunkDiameter, 0.35);
  EXPECT_TRUE(orchardLayout("plum-v-winter").vShaped);
  for (const std::string& n : orchardLayoutNames()) EXPECT_EQ(orchardLayout(n).name, n);
  EXPECT_THROW(orchardLayout("cherry-winter"), Error);
  EXPECT_THROW(orchardLayout("plum-autumn"), Error);
}

TEST(SynthOrchard, RejectsBadOptionsNamingThem) {
  OrchardSceneOptions o = scene("plum-winter", 1);
  o.camera.height = 1;
  try {
    renderOrchard(o);
    FAIL() << "no error";
  } catch (const ParamError& e) {
    EXPECT_NE(std::string(e.what()).find("camera.height"), std::string::npos) << e.what();
  }
}

TEST(SynthOrchard, SameSeedIsBitIdenticalOtherSeedDiffers) {
  for (const char* layout : {"plum-winter", "plum-spring"}) {
    const SyntheticFrame a = renderOrchard(scene(layout, 7));
    const SyntheticFrame b = renderOrchard(scene(layout, 7));
    const SyntheticFrame c = renderOrchard(scene(layout, 8));
    EXPECT_TRUE(sameBits(a.cloud, b.cloud)) << layout;
    EXPECT_EQ(a.labels, b.labels);
    ASSERT_EQ(a.truth.trunks.size(), b.truth.trunks.size());
    for (std::size_t i = 0; i < a.truth.trunks.size(); ++i) {
      EXPECT_EQ(a.truth.trunks[i].x, b.truth.trunks[i].x);
      EXPECT_EQ(a.truth.trunks[i].visible, b.truth.trunks[i].visible);
    }
    EXPECT_FALSE(sameBits(a.cloud, c.cloud)) << layout;
    EXPECT_NE(a.truth.trunks.front().x, c.truth.trunks.front().x);
    EXPECT_EQ(a.truth.source, std::string("synth orchard ") + layout + " seed 7");
  }
}

TEST(SynthOrchard, CloudIsOrganizedWithMissingPoints) {
  const OrchardSceneOptions o = scene("plum-winter", 3, 320, 180);
  const SyntheticFrame f = renderOrchard(o);
  EXPECT_EQ(f.cloud.width, 320u);
  EXPECT_EQ(f.cloud.height, 180u);
  ASSERT_EQ(f.cloud.size(), 320u * 180u);
  EXPECT_EQ(f.labels.size(), f.cloud.size());
  EXPECT_EQ(f.cloud.rgb.size(), f.cloud.size());
  const std::size_t finite = f.cloud.countFinite();
  EXPECT_GT(finite, f.cloud.size() / 2);  // ground and trees fill most of the view...
  EXPECT_LT(finite, f.cloud.size());      // ...but sky, range and dropouts leave holes
  for (std::size_t i = 0; i < f.cloud.size(); ++i) {
    if (!f.cloud.points[i].allFinite()) continue;
    EXPECT_LE(f.cloud.points[i].norm(), o.camera.maxRange + 1e-3);
  }
}

// Truth positions must sit on the rendered trunks: every visible truth has trunk
// pixels around its axis, and every trunk pixel is on some truth's trunk.
TEST(SynthOrchard, TruthTrunksLieOnRenderedTrunks) {
  for (const char* layout : {"plum-winter", "walnut-spring"}) {
    OrchardSceneOptions o = scene(layout, 11, 640, 360);
    o.cameraYawDeg = 20;
    o.slopeDeg = 4;  // a tilted plane exercises the ground frame
    o.camera = ideal(o.camera);
    const SyntheticFrame f = renderOrchard(o);
    const auto& trunks = f.truth.trunks;
    // Trunks grow up (not along the plane normal) with a lean of <= 3 deg, so
    // at height z the axis is off by z tan(3 deg + slope); plus the 4 % base
    // flare and the joints' 8 mm wobble (11 mm diagonally).
    const double tilt = std::tan((3 + o.slopeDeg) * kPi / 180);
    auto near = [&](const TrunkTruth& t, const Eigen::Vector3d& g) {
      return std::hypot(g.x() - t.x, g.y() - t.y) <= t.diameter / 2 * 1.04 + 0.012 + g.z() * tilt + 0.005;
    };
    std::vector<int> hits(trunks.size(), 0);
    int trunkPoints = 0;
    for (std::size_t i = 0; i < f.cloud.size(); ++i) {
      if (!f.cloud.points[i].allFinite() || !isLabel(f, i, SynthLabel::Trunk)) continue;
      const Eigen::Vector3d g = toGround(f, i);
      if (g.z() > 1.3) continue;  // the visibility count stops at the canopy bottom (<= 1.3 m)
      ++trunkPoints;
      bool onOne = false;
      for (std::size_t t = 0; t < trunks.size(); ++t)
        if (near(trunks[t], g)) {
          ++hits[t];
          onOne = true;
        }
      EXPECT_TRUE(onOne) << layout << ": trunk point at " << g.transpose() << " on no truth trunk";
      if (!onOne) break;
    }
    EXPECT_GT(trunkPoints, 500) << layout;
    int visible = 0;
    for (std::size_t t = 0; t < trunks.size(); ++t) {
      if (!trunks[t].visible || std::hypot(trunks[t].x, trunks[t].y) > 12) continue;
      ++visible;
      EXPECT_GE(hits[t], 5) << layout << ": visible truth " << t << " at " << trunks[t].x << ", "
                            << trunks[t].y;
    }
    EXPECT_GE(visible, 3) << layout;
  }
}

TEST(SynthOrchard, VisibleTrunksAreWithinRangeAndFieldOfView) {
  for (double yaw : {0.0, 30.0}) {
    OrchardSceneOptions o = scene("plum-winter", 5, 640, 360);
    o.cameraYawDeg = yaw;
    const SyntheticFrame f = renderOrchard(o);
    const Eigen::Isometry3d groundToSensor = f.sensorToGround.inverse();
    const double fx = 0.5 * o.camera.width / std::tan(o.camera.hfovDeg * kPi / 360);
    int visible = 0, hidden = 0;
    for (std::size_t t = 0; t < f.truth.trunks.size(); ++t) {
      const TrunkTruth& tr = f.truth.trunks[t];
      if (!tr.visible) {
        ++hidden;
        continue;
      }
      ++visible;
      EXPECT_LE(std::hypot(tr.x, tr.y), o.camera.maxRange);
      EXPECT_GE(f.trunkPixels[t], o.minVisiblePixels);
      // Some point of the trunk surface (0-1 m up) projects into the image.
      bool inImage = false;
      for (double z = 0; z <= 1.0 && !inImage; z += 0.1) {
        for (int a = 0; a < 16 && !inImage; ++a) {
          const double r = tr.diameter / 2 + 0.05, ang = 2 * kPi * a / 16;
          const Eigen::Vector3d b =
              groundToSensor * Eigen::Vector3d(tr.x + r * std::cos(ang), tr.y + r * std::sin(ang), z);
          if (b.x() <= 0) continue;
          const double u = o.camera.width / 2.0 - fx * b.y() / b.x(),
                       v = o.camera.height / 2.0 - fx * b.z() / b.x();
          inImage = u >= 0 && u < o.camera.width && v >= 0 && v < o.camera.height;
        }
      }
      EXPECT_TRUE(inImage) << "yaw " << yaw << ": visible trunk at " << tr.x << ", " << tr.y;
    }
    EXPECT_GE(visible, 5) << "yaw " << yaw;
    EXPECT_GT(hidden, visible) << "rows extend beyond the view";
  }
}

TEST(SynthOrchard, NoiseGrowsWithRangeSquared) {
  OrchardSceneOptions o = scene("plum-winter", 2, 640, 360);
  o.camera = ideal(o.camera);
  const SyntheticFrame clean = renderOrchard(o);
  o.camera.noiseCoeff = 0.004;
  const SyntheticFrame noisy = renderOrchard(o);
  std::vector<double> nearRes, farRes;
  for (std::size_t i = 0; i < clean.cloud.size(); ++i) {
    if (!isLabel(clean, i, SynthLabel::Ground)) continue;
    const Eigen::Vector3f& a = clean.cloud.points[i];
    const Eigen::Vector3f& b = noisy.cloud.points[i];
    if (!a.allFinite() || !b.allFinite()) continue;
    const double r = a.norm(), res = std::abs(b.norm() - r);
    if (r >= 3.5 && r < 4.5) nearRes.push_back(res);
    if (r >= 11.5 && r < 12.5) farRes.push_back(res);
  }
  ASSERT_GT(nearRes.size(), 200u);
  ASSERT_GT(farRes.size(), 100u);
  auto median = [](std::vector<double> v) {
    std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
    return v[v.size() / 2];
  };
  const double mn = median(nearRes), mf = median(farRes);
  // Median |N(0, s)| = 0.674 s with s = 0.004 r^2: ~0.043 m at 4 m, ~0.39 m at 12 m.
  EXPECT_NEAR(mn, 0.674 * 0.004 * 16, 0.5 * 0.674 * 0.004 * 16);
  EXPECT_GT(mf / mn, 5.0) << "near " << mn << " far " << mf;
}

TEST(SynthOrchard, DropoutsRiseLinearlyWithRange) {
  OrchardSceneOptions o = scene("plum-winter", 6, 640, 360);
  o.camera = ideal(o.camera);
  const SyntheticFrame clean = renderOrchard(o);
  o.camera.dropoutNear = 0.02;
  o.camera.dropoutFar = 0.3;
  const SyntheticFrame dropped = renderOrchard(o);
  int nearAll = 0, nearLost = 0, farAll = 0, farLost = 0;
  for (std::size_t i = 0; i < clean.cloud.size(); ++i) {
    if (!clean.cloud.points[i].allFinite()) continue;
    const double r = clean.cloud.points[i].norm();
    const bool lost = !dropped.cloud.points[i].allFinite();
    if (r >= 2 && r < 4) nearAll++, nearLost += lost;
    if (r >= 12 && r < 16) farAll++, farLost += lost;
  }
  ASSERT_GT(nearAll, 2000);
  ASSERT_GT(farAll, 2000);
  // Expected: 0.02 + 0.28 * r / 20, i.e. 0.062 at 3 m and 0.216 at 14 m.
  EXPECT_NEAR(double(nearLost) / nearAll, 0.062, 0.015);
  EXPECT_NEAR(double(farLost) / farAll, 0.216, 0.03);
}

// Flying pixels only move points along their ray to a depth between the two
// sides of a depth jump.
TEST(SynthOrchard, FlyingPixelsSitBetweenForegroundAndBackground) {
  OrchardSceneOptions o = scene("plum-winter", 8, 640, 360);
  o.camera = ideal(o.camera);
  const SyntheticFrame clean = renderOrchard(o);
  o.camera.flyingPixels = 0.3;
  const SyntheticFrame fly = renderOrchard(o);
  const int W = o.camera.width, H = o.camera.height;
  int moved = 0;
  for (int v = 0; v < H; ++v) {
    for (int u = 0; u < W; ++u) {
      const std::size_t i = static_cast<std::size_t>(v) * W + u;
      const Eigen::Vector3f& a = clean.cloud.points[i];
      const Eigen::Vector3f& b = fly.cloud.points[i];
      // Moving across maxRange (either way) turns a point on or off; skip those.
      if (!a.allFinite() || !b.allFinite() || a == b) continue;
      EXPECT_LT((a.normalized() - b.normalized()).norm(), 1e-5) << "moved off its ray";
      // Depths of the 4 neighbours; a neighbour without a point (sky, or a
      // return beyond maxRange) may be the other side of the jump: skip.
      double lo = a.norm(), hi = a.norm();
      bool known = true;
      const int nu[4] = {u - 1, u + 1, u, u}, nv[4] = {v, v, v - 1, v + 1};
      for (int k = 0; k < 4; ++k) {
        if (nu[k] < 0 || nu[k] >= W || nv[k] < 0 || nv[k] >= H) continue;
        const Eigen::Vector3f& q = clean.cloud.points[static_cast<std::size_t>(nv[k]) * W + nu[k]];
        known = known && q.allFinite();
        if (!q.allFinite()) continue;
        lo = std::min(lo, double(q.norm()));
        hi = std::max(hi, double(q.norm()));
      }
      if (!known) continue;
      ++moved;
      EXPECT_GT(hi - lo, 0.25) << "not at a depth jump";
      EXPECT_GE(b.norm(), lo - 1e-3);
      EXPECT_LE(b.norm(), hi + 1e-3);
    }
  }
  EXPECT_GT(moved, 100);
  EXPECT_LT(moved, W * H / 20);
}

TEST(SynthOrchard, FarGroundIsSparse) {
  OrchardSceneOptions o = scene("plum-winter", 4, 640, 360);
  o.camera.noiseCoeff = 0;  // keep points in their annulus; dropouts stay realistic
  const SyntheticFrame f = renderOrchard(o);
  auto density = [&](double r0, double r1) {
    int n = 0;
    for (std::size_t i = 0; i < f.cloud.size(); ++i) {
      if (!f.cloud.points[i].allFinite() || !isLabel(f, i, SynthLabel::Ground)) continue;
      const Eigen::Vector3d g = toGround(f, i);
      const double d = std::hypot(g.x(), g.y());
      if (d >= r0 && d < r1 && std::abs(std::atan2(g.y(), g.x())) < kPi / 6) ++n;
    }
    return n / ((kPi / 3) * 0.5 * (r1 * r1 - r0 * r0));
  };
  const double d4 = density(3.5, 4.5), d12 = density(11.5, 12.5);
  EXPECT_GT(d4, 100) << "points per m^2 at 4 m";
  EXPECT_GT(d12, 0) << "some ground at 12 m";
  EXPECT_GT(d4, 8 * d12) << "4 m: " << d4 << "/m^2, 12 m: " << d12 << "/m^2";
}

// Leaves stop most rays that cross a canopy: far trunks (behind the near trees)
// lose most of their pixels in spring. Tree positions are the same in both.
TEST(SynthOrchard, SpringCanopyHidesFarTrunks) {
  int winterFar = 0, springFar = 0;
  for (std::uint64_t seed : {1, 2}) {
    for (const char* layout : {"plum-winter", "plum-spring"}) {
      OrchardSceneOptions o = scene(layout, seed);
      o.camera = ideal(o.camera);
      const SyntheticFrame f = renderOrchard(o);
      int far = 0;
      for (std::size_t i = 0; i < f.cloud.size(); ++i)
        if (f.cloud.points[i].allFinite() && isLabel(f, i, SynthLabel::Trunk) &&
            f.cloud.points[i].norm() > 8)
          ++far;
      (std::string(layout) == "plum-winter" ? winterFar : springFar) += far;
    }
  }
  EXPECT_GT(winterFar, 1000);
  EXPECT_LT(springFar, 0.85 * winterFar) << "winter " << winterFar << " spring " << springFar;
}

TEST(SynthOrchard, OpticalFrameIsBodyFrameWithAxesSwapped) {
  OrchardSceneOptions o = scene("plum-spring", 9);
  const SyntheticFrame body = renderOrchard(o);
  o.camera.opticalFrame = true;
  const SyntheticFrame opt = renderOrchard(o);
  ASSERT_EQ(body.cloud.size(), opt.cloud.size());
  std::size_t checked = 0;
  for (std::size_t i = 0; i < body.cloud.size(); ++i) {
    const Eigen::Vector3f& b = body.cloud.points[i];
    const Eigen::Vector3f& p = opt.cloud.points[i];
    ASSERT_EQ(b.allFinite(), p.allFinite());
    if (!b.allFinite()) continue;
    EXPECT_EQ(p.x(), -b.y());  // right = -left
    EXPECT_EQ(p.y(), -b.z());  // down = -up
    EXPECT_EQ(p.z(), b.x());   // forward
    const Eigen::Vector3d gb = toGround(body, i), go = toGround(opt, i);
    EXPECT_LT((gb - go).norm(), 1e-4);
    ++checked;
  }
  EXPECT_GT(checked, 1000u);
}

namespace {

// A flat ground (z = 0) and a 2 m wide, 2 m tall wall across x = 5. The wall's
// points are 5 cm apart, several pixels at 640 x 360, so only splatting (not
// the one-point-per-pixel rule alone) can hide what lies behind it.
PointCloud wallWorld() {
  PointCloud w;
  for (double x = 0.5; x <= 12; x += 0.04)
    for (double y = -6; y <= 6; y += 0.04) w.points.emplace_back(float(x), float(y), 0.0f);
  for (double y = -1; y <= 1; y += 0.05)
    for (double z = 0.05; z <= 2; z += 0.05) w.points.emplace_back(5.0f, float(y), float(z));
  w.setUnorganized();
  w.source = "wall";
  return w;
}

}  // namespace

TEST(SynthReobserve, WallHidesTheGroundBehindIt) {
  const PointCloud world = wallWorld();
  SensorPose pose;
  pose.z = 1;
  pose.pitchDeg = 10;
  VirtualCamera cam = ideal(VirtualCamera{});
  cam.width = 640;
  cam.height = 360;
  const PointCloud seen = reobserveCloud(world, pose, cam, 1);
  ASSERT_EQ(seen.width, 640u);
  ASSERT_EQ(seen.height, 360u);
  const Eigen::Isometry3d toWorld = sensorToWorld(pose, false);
  int wall = 0, behind = 0, beside = 0, off = 0;
  for (const auto& p : seen.points) {
    if (!p.allFinite()) continue;
    const Eigen::Vector3d w = toWorld * p.cast<double>();
    // Without noise every output point is one of the world's points.
    const bool onGround = std::abs(w.z()) < 1e-4, onWall = std::abs(w.x() - 5) < 1e-4;
    if (!onGround && !onWall) ++off;
    if (onWall) ++wall;
    // The wall's shadow on the ground widens as |y| < x / 5 behind it.
    if (onGround && w.x() > 5.3 && std::abs(w.y()) < 0.9 * w.x() / 5) ++behind;
    if (onGround && w.x() > 6 && w.x() < 10 && std::abs(w.y()) > 2.5) ++beside;
  }
  EXPECT_EQ(off, 0);
  EXPECT_GT(wall, 1000);
  EXPECT_EQ(behind, 0);
  EXPECT_GT(beside, 300);
}

TEST(SynthReobserve, SensorEffectsAreSeededAndOpticalSwapsAxes) {
  const PointCloud world = wallWorld();
  SensorPose pose;
  pose.x = 0.2;
  pose.z = 1.2;
  pose.yawDeg = 5;
  pose.pitchDeg = 12;
  VirtualCamera cam;
  cam.width = 320;
  cam.height = 180;
  const PointCloud a = reobserveCloud(world, pose, cam, 3), b = reobserveCloud(world, pose, cam, 3);
  const PointCloud c = reobserveCloud(world, pose, cam, 4);
  EXPECT_TRUE(sameBits(a, b));
  EXPECT_FALSE(sameBits(a, c));
  EXPECT_LT(a.countFinite(), reobserveCloud(world, pose, ideal(cam), 3).countFinite()) << "dropouts";
  cam.opticalFrame = true;
  const PointCloud o = reobserveCloud(world, pose, cam, 3);
  ASSERT_EQ(o.size(), a.size());
  const Eigen::Isometry3d tb = sensorToWorld(pose, false), to = sensorToWorld(pose, true);
  for (std::size_t i = 0; i < a.size(); ++i) {
    ASSERT_EQ(a.points[i].allFinite(), o.points[i].allFinite());
    if (!a.points[i].allFinite()) continue;
    EXPECT_EQ(o.points[i].z(), a.points[i].x());
    EXPECT_LT((tb * a.points[i].cast<double>() - to * o.points[i].cast<double>()).norm(), 1e-4);
  }
}

// Re-observing merged ideal scans of a synthetic orchard (taken from other
// heights and headings, thinned to a quarter so that points are sparser than
// the pixels and splats must close the surfaces) must agree with ray tracing
// the same orchard from the pose: few points seen through surfaces, most of the
// visible ground found.
TEST(SynthReobserve, AgreesWithRayTracingOfTheSameOrchard) {
  OrchardSceneOptions base = scene("plum-winter", 3);
  base.slopeDeg = 0;      // ground frame = world frame rotated by the yaw
  base.grassPatches = 0;  // clutter is placed relative to each view
  base.obstacles = 0;
  base.extendRows = false;  // the same trees whatever the heading
  base.rows = 6;
  base.treesPerRow = 10;
  base.camera = ideal(base.camera);
  PointCloud world;
  Rng thin(5);
  for (double h : {1.5, 3.0}) {
    for (double yaw : {-40.0, 40.0}) {
      OrchardSceneOptions o = base;
      o.cameraHeight = h;
      o.cameraYawDeg = yaw;
      o.cameraPitchDeg = 15;
      const SyntheticFrame f = renderOrchard(o);
      const Eigen::Matrix3d rz =
          Eigen::AngleAxisd(yaw * kPi / 180, Eigen::Vector3d::UnitZ()).toRotationMatrix();
      for (const auto& p : f.cloud.points)
        if (p.allFinite() && thin.uniform() < 0.25)
          world.points.push_back((rz * (f.sensorToGround * p.cast<double>())).cast<float>());
    }
  }
  world.setUnorganized();
  OrchardSceneOptions t = base;
  t.cameraHeight = 1;
  t.cameraPitchDeg = 10;
  const SyntheticFrame ref = renderOrchard(t);
  SensorPose pose;
  pose.z = 1;
  pose.pitchDeg = 10;
  const PointCloud seen = reobserveCloud(world, pose, t.camera, 1);
  ASSERT_EQ(seen.size(), ref.cloud.size());
  const int W = t.camera.width, H = t.camera.height;
  int seenN = 0, leaks = 0, ground = 0, groundFound = 0;
  for (int i = 0; i < W * H; ++i) {
    const Eigen::Vector3f& r = ref.cloud.points[i];
    const Eigen::Vector3f& s = seen.points[i];
    if (s.allFinite()) {
      ++seenN;
      if (!r.allFinite() || s.norm() > r.norm() + 0.25f) ++leaks;
    }
    if (!r.allFinite() || !isLabel(ref, static_cast<std::size_t>(i), SynthLabel::Ground)) continue;
    ++ground;
    bool found = false;
    for (int dv = -1; dv <= 1 && !found; ++dv)
      for (int du = -1; du <= 1 && !found; ++du) {
        const int u = i % W + du, v = i / W + dv;
        if (u < 0 || v < 0 || u >= W || v >= H) continue;
        const Eigen::Vector3f& q = seen.points[v * W + u];
        found = q.allFinite() && std::abs(q.norm() - r.norm()) < 0.1f + 0.02f * r.norm();
      }
    groundFound += found;
  }
  EXPECT_GT(seenN, W * H / 10);
  EXPECT_LT(leaks, 0.03 * seenN) << leaks << " of " << seenN << " seen through a surface";
  EXPECT_GT(groundFound, 0.7 * ground) << groundFound << " of " << ground << " ground pixels";
}
