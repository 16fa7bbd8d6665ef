// Apple pipeline stages 1-4: distance and colour filters, Euclidean clustering
// (grid and kd-tree), the D_max test and the circular Hough split.
#include <gtest/gtest.h>

#include "core/apples/apple_scene.h"
#include "apples/apple_clustering.h"
#include "apples/apple_filters.h"
#include "apples/apple_split.h"
#include "rgbd/rgbd_io.h"

using namespace orchard;
using namespace orchard::apples;
using orchard::testing::renderScene;
using orchard::testing::SceneOptions;
using orchard::testing::SceneSphere;

namespace {

IndexList all(const PointCloud& c) {
  DistanceFilterParams p;
  p.zMin = 0, p.zMax = 20;
  return distanceFilter(c, p);
}

}  // namespace

TEST(AppleColourFilter, PaperDecisionFunctionsOnKnownColours) {
  const ColorFilterParams p;  // paper's Eq. (3)
  // Red apple (r = 0.63, g = 0.15): d1 = 0.040, d2 = 0.067 -> kept.
  EXPECT_TRUE(p.keep(200, 48, 70));
  // Bicoloured red-yellow (r = 0.5, g = 0.36): d1 = 0.0054 > 0, d2 = 0.038 -> kept.
  EXPECT_TRUE(p.keep(180, 130, 50));
  // Green leaf (r = 0.25, g = 0.55): d1 < 0.
  EXPECT_FALSE(p.keep(60, 130, 50));
  // Grey / white (r = g = 1/3): d1 = -0.0067 < 0 although d2 > 0: d1 alone rejects.
  EXPECT_FALSE(p.keep(128, 128, 128));
  EXPECT_FALSE(p.keep(255, 255, 255));
  // Yellow (r = g = 0.5): d1 = -0.01.
  EXPECT_FALSE(p.keep(200, 200, 0));
  EXPECT_FALSE(p.keep(0, 0, 0));  // black: R+G+B = 0
  // d2 alone can reject: with d1's row made permissive, a green-ish colour
  // with r < g/2 fails d2 = 0.12 r - 0.06 g.
  ColorFilterParams q;
  q.c11 = 1, q.c12 = 0;
  EXPECT_FALSE(q.keep(40, 100, 60));  // r = 0.2, g = 0.5: d2 = -0.006
  EXPECT_TRUE(q.keep(60, 100, 40));   // r = 0.3, g = 0.5: d2 = +0.006
  // Offsets shift the threshold: o1 = -0.02 rejects the weakly red bicoloured colour.
  ColorFilterParams o;
  o.o1 = -0.02;
  EXPECT_FALSE(o.keep(180, 130, 50));
  EXPECT_TRUE(o.keep(200, 48, 70));
}

TEST(AppleColourFilter, FilterAgreesWithKeepAndNeedsColour) {
  PointCloud c;
  const std::vector<std::array<int, 3>> rgb{{200, 48, 70}, {60, 130, 50}, {180, 130, 50}, {128, 128, 128}, {0, 0, 0}};
  for (const auto& x : rgb) {
    c.points.emplace_back(0, 0, 1);
    c.rgb.push_back(static_cast<std::uint32_t>(x[0] << 16 | x[1] << 8 | x[2]));
  }
  c.setUnorganized();
  const IndexList kept = colorFilter(c, all(c), ColorFilterParams{});
  EXPECT_EQ(kept, (IndexList{0, 2}));
  c.rgb.clear();
  EXPECT_THROW(colorFilter(c, all(c), ColorFilterParams{}), Error);
}

TEST(AppleColourFilter, TableIsTheRuleOnEveryColour) {
  // The (R, G) table of stages 2 and 7 against keep() on all 2^24 colours,
  // for the paper's rule (a table) and with an offset (keep() itself); and
  // the colours on the line d1 = 0 (R:G = 11:9, where float and double
  // differ) fall on the same side in both stages.
  ColorFilterParams shifted;
  shifted.o2 = 0.01;
  for (const ColorFilterParams& p : {ColorFilterParams{}, shifted}) {
    const ColourRule rule(p);
    long differ = 0, kept = 0;
    for (int r = 0; r < 256; ++r)
      for (int g = 0; g < 256; ++g)
        for (int b = 0; b < 256; ++b) {
          const auto R = static_cast<std::uint8_t>(r), G = static_cast<std::uint8_t>(g), B = static_cast<std::uint8_t>(b);
          differ += rule.keep(R, G, B) != p.keep(R, G, B);
          kept += p.keep(R, G, B);
        }
    EXPECT_EQ(differ, 0);
    EXPECT_GT(kept, 0);
  }
  PointCloud c;
  for (int k = 1; k <= 23; ++k) {
    c.points.emplace_back(0, 0, 1);
    c.rgb.push_back(static_cast<std::uint32_t>((11 * k) << 16 | (9 * k) << 8 | 40));
  }
  c.setUnorganized();
  const IndexList kept = colorFilter(c, all(c), ColorFilterParams{});
  const ColourRule rule{ColorFilterParams{}};
  for (int k = 1; k <= 23; ++k)
    EXPECT_EQ(std::count(kept.begin(), kept.end(), static_cast<std::uint32_t>(k - 1)) == 1,
              rule.keep(static_cast<std::uint8_t>(11 * k), static_cast<std::uint8_t>(9 * k), 40))
        << "R:G = 11:9 at k = " << k;
}

TEST(AppleDistanceFilter, KeepsTheBoxAndDropsMissingPoints) {
  PointCloud c;
  c.points = {{0, 0, 1.0f}, {0, 0, 2.5f}, {0.5f, 0, 1.0f}, {0, 0, 0.2f}, {NAN, NAN, NAN}, {-0.5f, 0.1f, 1.9f}};
  c.setUnorganized();
  DistanceFilterParams p;
  p.zMin = 0.3, p.zMax = 2.0, p.xMin = -1, p.xMax = 0.4;
  EXPECT_EQ(distanceFilter(c, p), (IndexList{0, 5}));
}

TEST(AppleClustering, SpheresFourMillimetresApartAreTwoClustersTouchingOnesOne) {
  SceneOptions o;
  o.backgroundZ = 0;  // spheres only
  o.f = 1000;         // 1 mm pixels at 1 m, like the paper's 1 mm x 1.1 mm
  const double r = 0.035;
  for (double gap : {0.004, 0.0}) {
    // Side by side at the same depth: the nearest points of the two fruits are
    // the gap apart (on their silhouettes).
    const auto f = renderScene({{{-r - gap / 2, 0, 1.0}, r}, {{r + gap / 2, 0, 1.0}, r}}, o);
    const PointCloud cloud = rgbdToCloud(*f);
    const IndexList in = all(cloud);
    ClusteringParams p;
    const auto grid = euclideanClustersGrid(cloud, in, p, f->intrinsics);
    const auto tree = euclideanClustersKdTree(cloud, in, p);
    EXPECT_EQ(grid.size(), gap > 0 ? 2u : 1u) << "gap " << gap;
    // Both implementations give exactly the same clusters.
    EXPECT_EQ(grid, tree) << "gap " << gap;
  }
}

TEST(AppleClustering, GridMatchesKdTreeOnANoisyScene) {
  SceneOptions o;
  o.depthNoise = 0.002;
  o.seed = 4;
  std::vector<SceneSphere> s{{{-0.1, 0.0, 1.0}, 0.035}, {{-0.03, 0.0, 1.01}, 0.036}, {{0.12, 0.05, 0.9}, 0.03}};
  const auto f = renderScene(s, o);
  const PointCloud cloud = rgbdToCloud(*f);
  const IndexList in = colorFilter(cloud, all(cloud), ColorFilterParams{});
  ClusteringParams p;
  const auto grid = euclideanClusters(cloud, in, p, &f->intrinsics);
  p.method = ClusterMethod::KdTree;
  const auto tree = euclideanClusters(cloud, in, p, &f->intrinsics);
  ASSERT_FALSE(grid.empty());
  EXPECT_EQ(grid, tree);
  // min_cluster drops the small fragments the noise leaves at the rims.
  for (const auto& c : grid) EXPECT_GE(c.size(), 165u);
}

TEST(AppleSplit, MaxPointDistanceIsExact) {
  // A slab, a fruit's front cap (the shape it meets most) and two blobs (the
  // longest pair spans the gap): the pruned search equals the brute force.
  for (int shape = 0; shape < 3; ++shape) {
    PointCloud c;
    Rng rng(3 + shape);
    for (int i = 0; i < 400; ++i) {
      Eigen::Vector3f q;
      if (shape == 0) {
        q = {static_cast<float>(rng.uniform(-0.05, 0.05)), static_cast<float>(rng.uniform(-0.02, 0.02)),
             static_cast<float>(1 + rng.uniform(-0.01, 0.01))};
      } else if (shape == 1) {
        const double th = rng.uniform(0, 1.2), ph = rng.uniform(0, 2 * M_PI);
        q = {static_cast<float>(0.04 * std::sin(th) * std::cos(ph)), static_cast<float>(0.04 * std::sin(th) * std::sin(ph)),
             static_cast<float>(1 - 0.04 * std::cos(th))};
      } else {
        const double side = i % 2 ? 0.06 : -0.06;
        q = {static_cast<float>(side + rng.uniform(-0.01, 0.01)), static_cast<float>(rng.uniform(-0.01, 0.01)),
             static_cast<float>(1 + rng.uniform(-0.01, 0.01))};
      }
      c.points.push_back(q);
    }
    c.setUnorganized();
    IndexList idx(c.size());
    for (std::uint32_t i = 0; i < idx.size(); ++i) idx[i] = i;
    float brute = 0;
    for (std::size_t i = 0; i < c.size(); ++i)
      for (std::size_t j = i + 1; j < c.size(); ++j) brute = std::max(brute, (c.points[i] - c.points[j]).norm());
    EXPECT_EQ(maxPointDistance(c, idx), brute) << "shape " << shape;
  }
}

TEST(AppleSplit, HoughSeparatesTwoTouchingApplesAndLeavesOneAlone) {
  SceneOptions o;
  o.f = 1000;
  o.backgroundZ = 0;
  const double r = 0.035;
  const auto f = renderScene({{{-r, 0, 1.0}, r}, {{r, 0, 1.0}, r}, {{0.0, 0.15, 1.0}, r}}, o);
  const PointCloud cloud = rgbdToCloud(*f);
  const auto clusters = euclideanClusters(cloud, all(cloud), ClusteringParams{}, &f->intrinsics);
  ASSERT_EQ(clusters.size(), 2u);  // the touching pair (larger) and the lone apple
  const SplitResult s = splitClusters(cloud, clusters, SplitParams{}, &f->intrinsics);
  ASSERT_EQ(s.diameters.size(), 2u);
  EXPECT_GE(s.diameters[0], 0.1);           // the pair spans ~140 mm >= D_max
  EXPECT_NEAR(s.diameters[1], 2 * r, 0.005);  // one apple: below D_max, not split
  ASSERT_EQ(s.clusters.size(), 3u);
  ASSERT_EQ(s.circles.size(), 2u);
  // The two circles sit on the two fruits' image centres, with their radius.
  const auto& k = f->intrinsics;
  std::vector<double> us{s.circles[0].u, s.circles[1].u};
  std::sort(us.begin(), us.end());
  EXPECT_NEAR(us[0], k.cx - k.fx * r, 4);
  EXPECT_NEAR(us[1], k.cx + k.fx * r, 4);
  for (const auto& c : s.circles) {
    EXPECT_NEAR(c.v, k.cy, 4);
    EXPECT_NEAR(c.radius, k.fx * r, 5);
    EXPECT_TRUE(c.inImage);
  }
  // Each piece holds one fruit: all its points on one side of x = 0.
  for (const auto& piece : s.clusters) {
    if (piece.circle < 0) continue;
    EXPECT_EQ(piece.parent, 0);
    int left = 0, right = 0;
    for (auto i : piece.indices) (cloud.points[i].x() < 0 ? left : right)++;
    EXPECT_TRUE(left == 0 || right == 0) << left << " / " << right;
    EXPECT_GT(piece.indices.size(), 1000u);
  }
}

TEST(AppleSplit, WorksWithoutIntrinsicsInAnOrthographicView) {
  SceneOptions o;
  o.f = 1000;
  o.backgroundZ = 0;
  const double r = 0.035;
  const auto f = renderScene({{{-r, 0, 1.0}, r}, {{r, 0, 1.0}, r}}, o);
  PointCloud cloud = rgbdToCloud(*f);
  // An unorganized cloud: no pixel grid, no intrinsics.
  PointCloud flat;
  for (std::size_t i = 0; i < cloud.size(); ++i)
    if (cloud.points[i].allFinite()) flat.points.push_back(cloud.points[i]), flat.rgb.push_back(cloud.rgb[i]);
  flat.setUnorganized();
  const auto clusters = euclideanClusters(flat, all(flat), ClusteringParams{}, nullptr);
  ASSERT_EQ(clusters.size(), 1u);
  const SplitResult s = splitClusters(flat, clusters, SplitParams{}, nullptr);
  EXPECT_EQ(s.clusters.size(), 2u);
  for (const auto& c : s.circles) EXPECT_FALSE(c.inImage);
}
