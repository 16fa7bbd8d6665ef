// The terrain stage 3 keeps its ground by (terrain.h): followed where the
// ground bends, the plane where it is flat, the same whatever the order.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numeric>

#include "framework/cloud.h"
#include "framework/rng.h"
#include "trunks/ground_extract.h"
#include "trunks/point_draw.h"
#include "trunks/terrain.h"

using namespace orchard;
using namespace orchard::trunks;

namespace {

// Ground seen from a sensor at the origin over x 1-12 m, y +-6 m, with
// height(x) above the plane z = 0, 1 cm of noise, and grass tufts up to
// 0.2 m tall on a fifth of it (what a wide band would lift a surface by).
PointCloud groundOf(double (*height)(double), int n, std::uint64_t seed) {
  Rng rng(seed);
  PointCloud c;
  for (int i = 0; i < n; ++i) {
    const double x = rng.uniform(1, 12), y = rng.uniform(-6, 6);
    const double grass = rng.uniform() < 0.2 ? rng.uniform(0, 0.2) : 0;
    c.points.emplace_back(static_cast<float>(x), static_cast<float>(y),
                          static_cast<float>(height(x) + grass + 0.01 * rng.normal()));
  }
  c.setUnorganized();
  return c;
}

double flat(double) { return 0; }
// A crest 3 m out, falling off on both sides: 0.07 m down at 1 m, 0.6 m at
// 9 m, 1.35 m at 12 m (the pine plot's views bent so, more gently).
double crest(double x) { return -0.0167 * (x - 3) * (x - 3); }

std::vector<std::uint32_t> drawsOf(const PointCloud& c) {
  std::vector<std::uint32_t> d;
  for (const auto& p : c.points) d.push_back(pointDraw(p, drawSeed(1, 7)));
  return d;
}

}  // namespace

TEST(Terrain, AFlatGroundStaysThePlane) {
  const PointCloud c = groundOf(flat, 40000, 3);
  const auto draws = drawsOf(c);
  const Terrain t = fitTerrain(c.points, &draws, Eigen::Isometry3f::Identity(), 0.25f);
  EXPECT_EQ(t.fitPoints, 0) << "no better than the plane: not used";
  EXPECT_EQ(t.at(11, 5), 0.f);
}

TEST(Terrain, AGroundThatBendsIsFollowedAndStage3KeepsAllOfIt) {
  const PointCloud c = groundOf(crest, 40000, 4);
  const auto draws = drawsOf(c);
  const Terrain t = fitTerrain(c.points, &draws, Eigen::Isometry3f::Identity(), 0.25f);
  ASSERT_GT(t.fitPoints, 0);
  for (double x : {1.5, 3.0, 6.0, 9.0, 11.5})
    EXPECT_NEAR(t.at(static_cast<float>(x), 0), crest(x), 0.03) << "at " << x << " m, under the grass";
  // Clamped to what it was fitted to: no run-off beyond the view.
  EXPECT_GE(t.at(40, 0), t.lo);
  EXPECT_NEAR(t.lo, crest(12), 0.08);

  GroundExtractParams on, off;
  off.followTerrain = false;
  const std::size_t kept = extractGround(c, c.points, Eigen::Isometry3f::Identity(), on, {}, &draws).indices.size();
  const std::size_t planeOnly = extractGround(c, c.points, Eigen::Isometry3f::Identity(), off, {}, &draws).indices.size();
  EXPECT_GT(kept, c.size() * 98 / 100) << "every ground point within T_p of the terrain";
  // The plane keeps only where the crest is within 0.25 m of it: 1-6.9 m.
  EXPECT_LT(planeOnly, c.size() * 60 / 100);
  const auto g = extractGround(c, c.points, Eigen::Isometry3f::Identity(), on, {}, &draws);
  EXPECT_FLOAT_EQ(g.sampleHeight[0], c.points[0].z()) << "heights stay measured from the plane";
}

// The fit's points are chosen by draw: a shuffled cloud gives the same
// surface (to the rounding of sums taken in another order).
TEST(Terrain, TheSameSurfaceWhateverTheOrder) {
  PointCloud c = groundOf(crest, 30000, 5);
  const auto draws = drawsOf(c);
  const Terrain a = fitTerrain(c.points, &draws, Eigen::Isometry3f::Identity(), 0.25f);
  std::vector<std::size_t> order(c.size());
  std::iota(order.begin(), order.end(), 0);
  Rng rng(9);
  for (std::size_t i = order.size() - 1; i > 0; --i) std::swap(order[i], order[rng.below(static_cast<std::uint32_t>(i + 1))]);
  std::vector<Eigen::Vector3f> shuffled;
  std::vector<std::uint32_t> shuffledDraws;
  for (std::size_t i : order) shuffled.push_back(c.points[i]), shuffledDraws.push_back(draws[i]);
  const Terrain b = fitTerrain(shuffled, &shuffledDraws, Eigen::Isometry3f::Identity(), 0.25f);
  ASSERT_GT(a.fitPoints, 0);
  EXPECT_EQ(a.fitPoints, b.fitPoints);
  for (float x : {2.f, 6.f, 10.f}) EXPECT_NEAR(a.at(x, 1), b.at(x, 1), 1e-4);
}
