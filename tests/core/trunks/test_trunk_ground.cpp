// Stages 1-3: sampling, RANSAC ground plane, ground frame and extraction.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "framework/cloud.h"
#include "framework/errors.h"
#include "framework/rng.h"
#include "trunks/ground_extract.h"
#include "trunks/ground_plane.h"
#include "trunks/sampling.h"

using namespace orchard;
using namespace orchard::trunks;

namespace {

// n.p + d = 0 with n = normalize(0.15, -0.2, 1), d = 1.3: a pitched and rolled
// camera 1.3 m above the ground; 40 % of the points are outliers in a box.
PointCloud tiltedPlaneWithOutliers(int n, double outlierFraction, std::uint64_t seed) {
  const Eigen::Vector3f normal = Eigen::Vector3f(0.15f, -0.2f, 1.f).normalized();
  const float d = 1.3f;
  Rng rng(seed);
  PointCloud c;
  for (int i = 0; i < n; ++i) {
    if (rng.uniform() < outlierFraction) {
      c.points.emplace_back(rng.uniform(0, 15), rng.uniform(-8, 8), rng.uniform(-1.5, 2));
    } else {
      const float x = static_cast<float>(rng.uniform(0.5, 15)), y = static_cast<float>(rng.uniform(-8, 8));
      const float z = (-d - normal.x() * x - normal.y() * y) / normal.z() + static_cast<float>(0.01 * rng.normal());
      c.points.emplace_back(x, y, z);
    }
  }
  c.setUnorganized();
  return c;
}

}  // namespace

TEST(Sampling, ExactSizeDeterministicAndSkipsMissingPoints) {
  PointCloud c;
  for (int i = 0; i < 10000; ++i)
    c.points.emplace_back(i % 7 == 0 ? NAN : static_cast<float>(i), 0.f, 0.f);
  SamplingParams p;
  p.sampleSize = 2000;
  const auto a = randomSample(c, p), b = randomSample(c, p);
  ASSERT_EQ(a.size(), 2000u);
  double mean = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_TRUE(std::isfinite(a[i].x()));
    EXPECT_EQ(a[i], b[i]);
    if (i) {
      EXPECT_LT(a[i - 1].x(), a[i].x());  // cloud order, no duplicates
    }
    mean += a[i].x();
  }
  EXPECT_NEAR(mean / a.size(), 5000, 250);  // uniform over the cloud
  p.seed = 2;
  EXPECT_NE(randomSample(c, p)[0], a[0]);
  p.sampleSize = 100000;
  EXPECT_EQ(randomSample(c, p).size(), c.countFinite());
}

// The sample is a set of points, not of positions in the cloud: the same
// cloud reversed (or shuffled, or without its NaNs) gives the same points.
TEST(Sampling, SameSetWhateverTheCloudsOrder) {
  PointCloud c;
  for (int i = 0; i < 20000; ++i)
    c.points.emplace_back(i % 5 == 0 ? NAN : static_cast<float>(i) * 0.001f, static_cast<float>(i % 13), 1.f);
  PointCloud reversed = c;
  std::reverse(reversed.points.begin(), reversed.points.end());
  SamplingParams p;
  p.sampleSize = 5000;
  auto a = randomSample(c, p), b = randomSample(reversed, p);
  ASSERT_EQ(a.size(), 5000u);
  ASSERT_EQ(b.size(), 5000u);
  const auto less = [](const Eigen::Vector3f& u, const Eigen::Vector3f& v) { return u.x() < v.x(); };
  std::sort(a.begin(), a.end(), less);
  std::sort(b.begin(), b.end(), less);
  EXPECT_EQ(a, b);
}

TEST(GroundPlane, RansacRecoversTiltedPlaneWithFortyPercentOutliers) {
  const PointCloud c = tiltedPlaneWithOutliers(20000, 0.4, 3);
  GroundPlaneParams p;
  p.threshold = 0.05;
  const GroundPlane g = fitGroundPlane(c.points, p);
  const Eigen::Vector3f truth = Eigen::Vector3f(0.15f, -0.2f, 1.f).normalized();
  const double angleDeg = std::acos(std::min(1.f, g.normal.dot(truth))) * 180 / M_PI;
  EXPECT_LT(angleDeg, 0.5);
  EXPECT_NEAR(g.d, 1.3, 0.02);
  EXPECT_NEAR(g.sampleInliers, 12000, 600);
  EXPECT_LT(g.rms, 0.02);
}

TEST(GroundPlane, RefitGivesAnAccuratePlaneFromFewHypotheses) {
  const PointCloud c = tiltedPlaneWithOutliers(20000, 0.4, 5);
  GroundPlaneParams p;
  p.iterations = 20;  // few hypotheses (each all-inlier with p = 0.6^3): the raw winner is rough
  p.threshold = 0.1;
  const Eigen::Vector3f truth = Eigen::Vector3f(0.15f, -0.2f, 1.f).normalized();
  p.refit = true;
  const double withRefit = std::acos(std::min(1.f, fitGroundPlane(c.points, p).normal.dot(truth)));
  EXPECT_LT(withRefit * 180 / M_PI, 0.3);
}

TEST(GroundPlane, NoGroundWithinTiltGivesClearError) {
  PointCloud wall;
  for (int i = 0; i < 1000; ++i) wall.points.emplace_back(5.f, (i % 40) * 0.1f, (i / 40) * 0.1f);
  GroundPlaneParams p;
  EXPECT_THROW(fitGroundPlane(wall.points, p), Error);
}

TEST(GroundFrame, SensorAboveOriginAndHeadingAlongX) {
  GroundPlane g;
  // Camera pitched 20 deg down, 1.2 m high: in the body frame the ground rises ahead.
  const double pitch = 20 * M_PI / 180;
  g.normal = Eigen::Vector3f(static_cast<float>(-std::sin(pitch)), 0, static_cast<float>(std::cos(pitch)));
  g.d = 1.2f;
  const Eigen::Isometry3f T = groundFromInput(g, InputFrame::Body);
  EXPECT_NEAR((T * Eigen::Vector3f::Zero()).z(), 1.2, 1e-5);
  EXPECT_NEAR((T * Eigen::Vector3f::Zero()).head<2>().norm(), 0, 1e-5);
  // A point on the plane straight ahead lands on z = 0 with y = 0, x > 0.
  const Eigen::Vector3f ahead(5.f, 0.f, static_cast<float>((-1.2 + std::sin(pitch) * 5) / std::cos(pitch)));
  const Eigen::Vector3f q = T * ahead;
  EXPECT_NEAR(q.z(), 0, 1e-4);
  EXPECT_NEAR(q.y(), 0, 1e-4);
  EXPECT_GT(q.x(), 4);
  // A point to the sensor's left has y > 0.
  EXPECT_GT((T * Eigen::Vector3f(0, 2, 0)).y(), 1.9);
}

TEST(GroundFrame, OpticalAxesGiveTheSameGroundCoordinates) {
  const PointCloud body = tiltedPlaneWithOutliers(5000, 0.2, 9);
  PointCloud optical = body;
  for (auto& p : optical.points) p = Eigen::Vector3f(-p.y(), -p.z(), p.x());  // body -> optical
  GroundPlaneParams pb, po;
  po.frame = InputFrame::Optical;
  const Eigen::Isometry3f Tb = groundFromInput(fitGroundPlane(body.points, pb), InputFrame::Body);
  const Eigen::Isometry3f To = groundFromInput(fitGroundPlane(optical.points, po), InputFrame::Optical);
  for (int i = 0; i < 50; ++i) EXPECT_LT(((Tb * body.points[i]) - (To * optical.points[i])).norm(), 1e-3);
}

TEST(GroundExtract, KeepsPointsWithinTpAndComputesPolarCoordinates) {
  PointCloud c;
  c.points = {{3, 0, 0.1f}, {3, 3, -0.2f}, {3, 0, 0.4f}, {NAN, 0, 0}, {0, -2, 0}};
  c.setUnorganized();
  GroundExtractParams p;
  const auto g = extractGround(c, c.points, Eigen::Isometry3f::Identity(), p);
  ASSERT_EQ(g.indices.size(), 3u);
  EXPECT_EQ(g.indices[2], 4u);
  EXPECT_NEAR(g.polar.range[1], std::sqrt(18.f), 1e-4);
  EXPECT_NEAR(g.polar.bearing[1], 45, 1e-3);
  EXPECT_NEAR(g.polar.bearing[2], -90, 1e-3);
  EXPECT_NEAR(g.samplePolar.bearing[0], 0, 1e-4);
  EXPECT_NEAR(g.sampleHeight[2], 0.4, 1e-6);
}

// Near ground, then grass tops beyond it on a sheet rising 0.1 m a metre,
// with the ground showing between them: the tilted sheet through the near
// ground has the most support, but the far ground lies under it.
TEST(GroundPlane, TheGroundIsTheLowestSurfaceNotTheGrassTopsBeyondIt) {
  Rng rng(11);
  std::vector<Eigen::Vector3f> pts;
  for (int i = 0; i < 3000; ++i)
    pts.emplace_back(static_cast<float>(rng.uniform(0.5, 1.5)), static_cast<float>(rng.uniform(-2, 2)), 0.f);
  for (int i = 0; i < 3000; ++i)
    pts.emplace_back(static_cast<float>(rng.uniform(2, 6)), static_cast<float>(rng.uniform(-3, 3)), 0.f);
  for (int i = 0; i < 4000; ++i) {
    const double x = rng.uniform(2, 6);
    pts.emplace_back(static_cast<float>(x), static_cast<float>(rng.uniform(-3, 3)), static_cast<float>(0.1 * (x - 1)));
  }
  for (auto& p : pts) p.z() += static_cast<float>(0.01 * rng.normal()) - 1.2f;  // sensor 1.2 m up
  GroundPlaneParams p;
  p.scorePoints = 10000;
  const auto tiltDeg = [](const GroundPlane& g) { return std::acos(std::min(1.f, g.normal.z())) * 180 / M_PI; };
  const GroundPlane lowest = fitGroundPlane(pts, p);
  EXPECT_LT(tiltDeg(lowest), 0.5);
  EXPECT_NEAR(lowest.d, 1.2, 0.03);
  p.lowest = false;
  const GroundPlane most = fitGroundPlane(pts, p);
  EXPECT_GT(tiltDeg(most), 3.0) << "support alone takes the grass tops (the paper's reading)";
}
