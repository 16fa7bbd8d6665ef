// Apple pipeline stages 5-6: RANSAC sphere fit and the overlap merge rule.
#include <gtest/gtest.h>

#include "apples/apple_sphere.h"

using namespace orchard;
using namespace orchard::apples;

namespace {

// The camera-facing cap (points with a normal towards the camera, within
// `capDeg` of the view axis) of a sphere, with Gaussian noise along the ray.
void addCap(PointCloud& c, IndexList& idx, const Eigen::Vector3d& centre, double r, int n, double noise, Rng& rng,
            double capDeg = 70) {
  const double cosMax = std::cos(capDeg * M_PI / 180);
  while (n > 0) {
    Eigen::Vector3d d(rng.normal(), rng.normal(), rng.normal());
    d.normalize();
    if (-d.z() < cosMax) continue;  // facing the camera: normal has negative z
    Eigen::Vector3d p = centre + r * d;
    p *= 1 + noise * rng.normal() / p.norm();
    idx.push_back(static_cast<std::uint32_t>(c.points.size()));
    c.points.push_back(p.cast<float>());
    --n;
  }
  c.setUnorganized();
}

AppleCluster clusterOf(const IndexList& idx, int parent, int circle = -1) {
  AppleCluster a;
  a.indices = idx;
  a.parent = parent;
  a.circle = circle;
  return a;
}

Sphere sphere(double x, double r) {
  Sphere s;
  s.centre = {x, 0, 1};
  s.radius = r;
  s.valid = true;
  s.inliers = 100;
  return s;
}

}  // namespace

TEST(AppleSphere, RansacRecoversCentreAndDiameterUnderNoise) {
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    Rng rng(seed * 11);
    PointCloud c;
    IndexList idx;
    const Eigen::Vector3d centre(0.05, -0.03, 1.02);
    const double r = 0.036;
    addCap(c, idx, centre, r, 3000, 0.0005, rng);  // 0.5 mm noise, as the Kinect's at ~1 m
    // Outliers: leaf points in front of the fruit must not pull the fit.
    for (int i = 0; i < 300; ++i) {
      idx.push_back(static_cast<std::uint32_t>(c.points.size()));
      c.points.emplace_back(static_cast<float>(rng.uniform(0.02, 0.08)), static_cast<float>(rng.uniform(-0.06, 0.0)),
                            static_cast<float>(rng.uniform(0.95, 0.99)));
    }
    c.setUnorganized();
    SphereFitParams p;
    p.seed = seed;
    Rng fitRng(seed);
    const Sphere s = fitSphereRansac(c, idx, p, fitRng);
    ASSERT_TRUE(s.valid);
    EXPECT_LT((s.centre - centre).norm(), 0.001) << "seed " << seed;
    EXPECT_NEAR(2 * s.radius, 2 * r, 0.001) << "seed " << seed;
    EXPECT_GT(s.inliers, 2000);
  }
}

TEST(AppleSphere, SameSeedSameSphereAndLimitsAreEnforced) {
  Rng rng(5);
  PointCloud c;
  IndexList idx;
  addCap(c, idx, {0, 0, 1}, 0.035, 800, 0.001, rng);
  SphereFitParams p;
  Rng a(9), b(9);
  const Sphere s1 = fitSphereRansac(c, idx, p, a), s2 = fitSphereRansac(c, idx, p, b);
  EXPECT_EQ(s1.centre, s2.centre);
  EXPECT_EQ(s1.radius, s2.radius);
  // The radius limits hold even when the fruit is larger: the best admissible
  // (small) sphere has far fewer inliers than the true one.
  p.radiusMax = 0.02;
  Rng r3(9);
  const Sphere limited = fitSphereRansac(c, idx, p, r3);
  if (limited.valid) {
    EXPECT_LE(limited.radius, 0.02);
    EXPECT_LT(limited.inliers, s1.inliers);
  }
  // Too few points.
  Rng r4(9);
  EXPECT_FALSE(fitSphereRansac(c, IndexList{0, 1, 2}, SphereFitParams{}, r4).valid);
}

TEST(AppleSphere, CentreIsBehindTheVisibleSurface) {
  // A flat-ish noisy cap admits inside-out spheres in front of it; the fit
  // must put the centre behind the surface the camera sees.
  Rng rng(7);
  PointCloud c;
  IndexList idx;
  addCap(c, idx, {0, 0, 1}, 0.04, 1500, 0.0015, rng, 35);
  Rng fit(1);
  const Sphere s = fitSphereRansac(c, idx, SphereFitParams{}, fit);
  ASSERT_TRUE(s.valid);
  EXPECT_GT(s.centre.z(), 0.96);
}

TEST(AppleMerge, OverlappingSpheresMergeDistantOnesDoNot) {
  PointCloud c;
  Rng rng(2);
  IndexList cap, a, b, d;
  addCap(c, cap, {0.0, 0, 1}, 0.035, 1200, 0.0003, rng);
  // One fruit split in two clusters by an occluding leaf along x = 0.
  for (auto i : cap) (c.points[i].x() < 0 ? a : b).push_back(i);
  addCap(c, d, {0.2, 0, 1}, 0.035, 600, 0.0003, rng);  // another fruit
  const std::vector<AppleCluster> clusters{clusterOf(a, 0), clusterOf(b, 1), clusterOf(d, 2)};
  // Each half's own sphere is a bit off; r_i + r_j = 70 mm > 20 mm between
  // their centres; 200 mm to the third.
  const std::vector<Sphere> spheres{sphere(-0.01, 0.035), sphere(0.01, 0.035), sphere(0.2, 0.035)};
  const auto apples = mergeApples(c, clusters, spheres, MergeParams{}, SphereFitParams{}, nullptr);
  ASSERT_EQ(apples.size(), 2u);
  EXPECT_EQ(apples[0].members, (std::vector<int>{0, 1}));
  EXPECT_EQ(apples[0].indices.size(), 1200u);
  EXPECT_EQ(apples[1].members, (std::vector<int>{2}));
  // The merged apple is refitted on the union of both clusters: the whole cap.
  EXPECT_NEAR(apples[0].centre.z(), 1.0, 0.001);
  EXPECT_NEAR(apples[0].centre.x(), 0.0, 0.001);
  EXPECT_NEAR(apples[0].diameter, 0.07, 0.001);
  EXPECT_NEAR(apples[1].diameter, 0.07, 1e-12);  // a single cluster keeps its sphere

  // The rule is strict: r_i + r_j equal to the distance does not merge, and a
  // margin demands that much overlap.
  const std::vector<Sphere> touching{sphere(0.0, 0.035), sphere(0.07, 0.035), sphere(0.2, 0.035)};
  EXPECT_EQ(mergeApples(c, clusters, touching, MergeParams{}, SphereFitParams{}, nullptr).size(), 3u);
  MergeParams margin;
  margin.margin = 0.06;  // overlap of the first pair is 50 mm
  EXPECT_EQ(mergeApples(c, clusters, spheres, margin, SphereFitParams{}, nullptr).size(), 3u);
}

TEST(AppleMerge, PiecesOfAHoughSplitStaySeparateEvenThroughAThirdCluster) {
  PointCloud c;
  Rng rng(3);
  IndexList a, b, m;
  addCap(c, a, {0.0, 0, 1}, 0.035, 400, 0.0003, rng);
  addCap(c, b, {0.066, 0, 1}, 0.035, 400, 0.0003, rng);
  addCap(c, m, {0.033, 0.0, 1}, 0.02, 200, 0.0003, rng);
  // a and b: two pieces of Euclidean cluster 0 (circles 0 and 1), overlapping by
  // 4 mm; m: another cluster overlapping both.
  const std::vector<AppleCluster> clusters{clusterOf(a, 0, 0), clusterOf(b, 0, 1), clusterOf(m, 1)};
  const std::vector<Sphere> spheres{sphere(0.0, 0.035), sphere(0.066, 0.035), sphere(0.033, 0.02)};
  const auto apples = mergeApples(c, clusters, spheres, MergeParams{}, SphereFitParams{}, nullptr);
  ASSERT_EQ(apples.size(), 2u);  // m joins one of the pieces, never both
  for (const auto& ap : apples) {
    const bool hasA = std::count(ap.members.begin(), ap.members.end(), 0) > 0;
    const bool hasB = std::count(ap.members.begin(), ap.members.end(), 1) > 0;
    EXPECT_FALSE(hasA && hasB);
  }
  // The paper's literal rule merges everything.
  MergeParams literal;
  literal.mergeSplitPieces = true;
  EXPECT_EQ(mergeApples(c, clusters, spheres, literal, SphereFitParams{}, nullptr).size(), 1u);
}

TEST(AppleMerge, PixelIsTheProjectedCentre) {
  PointCloud c;
  Rng rng(4);
  IndexList a;
  addCap(c, a, {0.1, -0.05, 1}, 0.035, 300, 0.0003, rng);
  CameraIntrinsics k;
  k.fx = k.fy = 500, k.cx = 320, k.cy = 240, k.width = 640, k.height = 480;
  const auto apples = mergeApples(c, {clusterOf(a, 0)}, {[] {
                                    Sphere s;
                                    s.centre = {0.1, -0.05, 1};
                                    s.radius = 0.035;
                                    s.valid = true;
                                    return s;
                                  }()},
                                  MergeParams{}, SphereFitParams{}, &k);
  ASSERT_EQ(apples.size(), 1u);
  EXPECT_NEAR(apples[0].u, 370, 1e-9);
  EXPECT_NEAR(apples[0].v, 215, 1e-9);
  // Without intrinsics, an unorganized cloud has no pixel.
  const auto noPixel = mergeApples(c, {clusterOf(a, 0)}, {sphere(0.1, 0.035)}, MergeParams{}, SphereFitParams{}, nullptr);
  EXPECT_TRUE(std::isnan(noPixel[0].u));
}
