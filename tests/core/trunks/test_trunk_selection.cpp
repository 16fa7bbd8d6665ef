// Stages 4-6 on a hand-made ground fan: polar images, coins and selection find
// a trunk from its shadow and reject an empty wedge with nothing above it.
#include <gtest/gtest.h>

#include <cmath>

#include "trunks/concavity.h"
#include "trunks/polar_images.h"
#include "trunks/rejection.h"
#include "trunks/tree_selection.h"

using namespace orchard::trunks;

namespace {

constexpr double kDeg = M_PI / 180;

struct Trunk {
  double range, bearingDeg, radius;
};

// Near range at which a ray of bearing b meets the trunk circle, or NaN.
double frontRange(const Trunk& t, double bDeg) {
  const double db = (bDeg - t.bearingDeg) * kDeg;
  const double s = t.range * std::sin(db);
  if (std::fabs(s) >= t.radius) return NAN;
  return t.range * std::cos(db) - std::sqrt(t.radius * t.radius - s * s);
}

// Ground from 1 to 15 m over +-40 deg, with the shadow of `trunk` removed and
// its surface added (below T_p to XYZ_P, all of it to the sample); `wedge` is a
// shadow-like empty band with nothing above it (e.g. a dropout).
ExtractedGround scene(const Trunk& trunk, double wedgeBearing, double wedgeFrom) {
  ExtractedGround g;
  for (double b = -40; b <= 40; b += 0.06) {
    const double front = frontRange(trunk, b);
    const bool inWedge = std::fabs(b - wedgeBearing) < 1.5;
    for (double r = 1; r <= 15; r += 0.03) {
      if (!std::isnan(front) && r > front) break;
      if (inWedge && r > wedgeFrom) break;
      g.polar.push_back(static_cast<float>(r), static_cast<float>(b));
      if (static_cast<int>(r * 100) % 7 == 0) {
        g.samplePolar.push_back(static_cast<float>(r), static_cast<float>(b));
        g.sampleHeight.push_back(0.f);
      }
    }
    if (!std::isnan(front)) {
      g.polar.push_back(static_cast<float>(front), static_cast<float>(b));  // trunk base
      for (double z = 0.3; z < 2; z += 0.02) {
        g.samplePolar.push_back(static_cast<float>(front), static_cast<float>(b));
        g.sampleHeight.push_back(static_cast<float>(z));
      }
    }
  }
  return g;
}

Selection runStages(const ExtractedGround& g, const SelectionParams& sp) {
  PolarParams pp;
  pp.maxRange = 20;
  const auto images = buildPolarImages(g.polar, 1.0, pp);
  ConcavityParams cp;
  const auto levels = detectConcavities(images, cp);
  return selectTrees(levels.back().finals, images.back(), g, SamplingDensity{}, sp);
}

}  // namespace

TEST(TreeSelection, FindsTrunkCentreFromItsShadowAndRejectsAnEmptyWedge) {
  const Trunk trunk{6, 10, 0.25};
  const auto g = scene(trunk, -20, 5);
  SelectionParams sp;
  sp.tO = 50;
  const Selection s = runStages(g, sp);
  const TrunkDetection* tree = nullptr;
  const TrunkDetection* wedge = nullptr;
  for (const auto& d : s.detections) {
    if (std::fabs(d.bearingDeg - 10) < 2) tree = &d;
    if (std::fabs(d.bearingDeg + 20) < 2) wedge = &d;
  }
  ASSERT_NE(tree, nullptr);
  EXPECT_TRUE(tree->accepted);
  const double tx = 6 * std::cos(10 * kDeg), ty = 6 * std::sin(10 * kDeg);
  EXPECT_LT(std::hypot(tree->x - tx, tree->y - ty), 0.12) << tree->x << " " << tree->y;
  EXPECT_NEAR(tree->diameter, 0.5, 0.15);
  ASSERT_NE(wedge, nullptr) << "the wedge is a concavity too";
  EXPECT_FALSE(wedge->accepted);
  EXPECT_EQ(wedge->rawScore, 0);
}

TEST(TreeSelection, ShadowEdgeModeReportsTheConcavityBottom) {
  const Trunk trunk{8, -5, 0.2};
  SelectionParams sp;
  sp.tO = 50;
  sp.position = TrunkPosition::ShadowEdge;
  const Selection s = runStages(scene(trunk, 30, 5), sp);
  bool found = false;
  for (const auto& d : s.detections)
    if (std::fabs(d.bearingDeg + 5) < 1) {
      found = true;
      EXPECT_NEAR(d.range, 8 - 0.2, 0.08);
    }
  EXPECT_TRUE(found);
}

TEST(TreeSelection, RangeCompensationScalesTheScore) {
  const Trunk trunk{10, 0, 0.25};
  SelectionParams sp;
  sp.tO = 1e9;
  sp.rangeExponent = 0;
  const auto g = scene(trunk, 30, 5);
  const Selection raw = runStages(g, sp);
  sp.rangeExponent = 1;
  const Selection comp = runStages(g, sp);
  ASSERT_FALSE(raw.detections.empty());
  ASSERT_EQ(raw.detections.size(), comp.detections.size());
  for (std::size_t i = 0; i < raw.detections.size(); ++i) {
    EXPECT_DOUBLE_EQ(raw.detections[i].score, raw.detections[i].rawScore);
    EXPECT_NEAR(comp.detections[i].score, raw.detections[i].rawScore * comp.detections[i].range / 5, 1e-6);
  }
}

TEST(PolarImages, HoleFillingClosesEnclosedRadialGapsButNotOpenShadows) {
  PolarGeometry g;
  g.mu = 0.05;
  g.thetaDeg = 0.1;
  g.rows = 300;  // 15 m
  g.cols = 3;
  cv::Mat occ = cv::Mat::zeros(g.rows, g.cols, CV_8U);
  // Column 0: ground every 4th row from 10 m inwards (gaps of 3 rows = 0.15 m).
  // Column 1: same, but empty beyond 8 m (an open shadow). Column 2: a 1 m gap.
  for (int r = 0; r < g.rows; r += 4) {
    const double range = g.rangeNearEdge(r);
    if (range < 10) occ.at<std::uint8_t>(r, 0) = 1;
    if (range < 8) occ.at<std::uint8_t>(r, 1) = 1;
    if (range < 10 && (range < 6 || range > 7)) occ.at<std::uint8_t>(r, 2) = 1;
  }
  PolarParams p;
  p.lateralFillDeg = 0;
  const int filled = fillHoles(occ, g, 1.0, p);
  EXPECT_GT(filled, 0);
  const int row9m = g.rowOfRange(9.0), row9mCol1 = g.rowOfRange(9.0);
  EXPECT_EQ(occ.at<std::uint8_t>(row9m, 0) + occ.at<std::uint8_t>(row9m + 1, 0) + occ.at<std::uint8_t>(row9m + 2, 0), 3);
  EXPECT_EQ(occ.at<std::uint8_t>(row9mCol1, 1), 0);  // the open shadow stays empty
  EXPECT_EQ(occ.at<std::uint8_t>(g.rowOfRange(6.5), 2), 0);  // 1 m > 0.003 * 6.5^2 m
  // At 3 m, 0.003 * 9 = 0.027 m < one 0.05 m row: nothing is filled there.
  EXPECT_EQ(occ.at<std::uint8_t>(g.rowOfRange(3.0) - 1, 0) + occ.at<std::uint8_t>(g.rowOfRange(3.0) - 2, 0) +
                occ.at<std::uint8_t>(g.rowOfRange(3.0) - 3, 0),
            1);
}

// Every level counts the points in its pixels, whether it was binned from the
// points or summed from the finest level's blocks (levels that nest: N = 2;
// N = 3 puts a level between whose pixels are no whole blocks). The points
// include ones on pixel boundaries, beyond the range, and 70,000 in one pixel.
TEST(PolarImages, EveryLevelCountsThePointsInItsPixels) {
  PolarPoints ground;
  std::uint32_t state = 12345;
  const auto uniform = [&](float lo, float hi) {
    state = state * 1664525u + 1013904223u;
    return lo + (hi - lo) * static_cast<float>(state >> 8) / 16777216.f;
  };
  for (int i = 0; i < 200000; ++i) ground.push_back(uniform(0.f, 22.f), uniform(-44.5f, 44.5f));
  for (int j = 1; j < 40; ++j)
    for (int b = -44; b <= 44; b += 4) ground.push_back(0.5f * static_cast<float>(j), static_cast<float>(b));
  for (int i = 0; i < 70000; ++i) ground.push_back(3.01f, 10.05f);  // over 0xFFFF in I_1 and I_N
  for (int levels : {2, 3}) {
    PolarParams p;
    p.levels = levels;
    p.holeAngle = 0;
    p.lateralFillDeg = 0;
    p.fovWall = false;
    p.sensorReach = false;
    p.maxRange = 19.75;  // I_1's top row is half a block of I_N's: rows count from range 0
    const auto images = buildPolarImages(ground, 1.0, p);
    ASSERT_EQ(images.size(), static_cast<std::size_t>(levels));
    for (const PolarImage& im : images) {
      const PolarGeometry& g = im.geometry;
      std::vector<std::uint32_t> expected(static_cast<std::size_t>(g.rows) * g.cols, 0);
      const float invMu = static_cast<float>(1.0 / g.mu), invTheta = static_cast<float>(1.0 / g.thetaDeg);
      for (std::size_t k = 0; k < ground.size(); ++k) {
        if (!(ground.range[k] < static_cast<float>(p.maxRange))) continue;
        const int row = g.rows - 1 - static_cast<int>(ground.range[k] * invMu);
        const int col = static_cast<int>((static_cast<float>(g.bearingMaxDeg) - ground.bearing[k]) * invTheta);
        if (row < 0 || row >= g.rows || col < 0 || col >= g.cols) continue;
        ++expected[static_cast<std::size_t>(row) * g.cols + col];
      }
      ASSERT_EQ(im.counts.rows, g.rows);
      ASSERT_EQ(im.counts.cols, g.cols);
      int differing = 0;
      for (int r = 0; r < g.rows; ++r)
        for (int c = 0; c < g.cols; ++c)
          differing += im.counts.at<std::uint16_t>(r, c) !=
                       std::min<std::uint32_t>(expected[static_cast<std::size_t>(r) * g.cols + c], 0xFFFF);
      EXPECT_EQ(differing, 0) << levels << " levels, " << g.rows << " x " << g.cols;
      EXPECT_EQ(im.counts.at<std::uint16_t>(g.rowOfRange(3.01), g.colOfBearing(10.05)), 0xFFFF);
    }
  }
}

TEST(PolarImages, KnownFieldOfViewWallsOffBearingsOutsideTheView) {
  PolarGeometry g;
  g.mu = 0.5;
  g.thetaDeg = 1;
  g.bearingMaxDeg = 50;
  g.rows = 20;  // 10 m
  g.cols = 100; // +50 .. -50 deg
  cv::Mat occ = cv::Mat::zeros(g.rows, g.cols, CV_8U);
  FieldOfView fov;
  fov.left = {{1.f, 45.f}, {10.f, 40.f}};   // the view narrows with range
  fov.right = {{1.f, -45.f}, {10.f, -40.f}};
  const int set = wallOffFieldOfView(occ, g, &fov);
  EXPECT_GT(set, 0);
  const int nearRow = g.rowOfRange(1.2), farRow = g.rowOfRange(9.7);
  EXPECT_EQ(occ.at<std::uint8_t>(nearRow, g.colOfBearing(47)), 1);   // outside
  EXPECT_EQ(occ.at<std::uint8_t>(nearRow, g.colOfBearing(43)), 0);   // inside
  EXPECT_EQ(occ.at<std::uint8_t>(farRow, g.colOfBearing(42)), 1);    // outside at 10 m
  EXPECT_EQ(occ.at<std::uint8_t>(farRow, g.colOfBearing(-38)), 0);
  EXPECT_EQ(occ.at<std::uint8_t>(farRow, g.colOfBearing(-42)), 1);
}

TEST(GroundExtractFov, SideColumnsOfAnOrganizedCloudGiveTheView) {
  // A 3 x 2 organized cloud from a sensor 1 m up: rays at +-30 deg bearing.
  orchard::PointCloud c;
  c.width = 3;
  c.height = 2;
  for (float x : {2.f, 4.f})
    for (float b : {30.f, 0.f, -30.f}) {
      const float rad = b * static_cast<float>(M_PI) / 180;
      c.points.emplace_back(x * std::cos(rad), x * std::sin(rad), -1.f);
    }
  Eigen::Isometry3f T = Eigen::Isometry3f::Identity();
  T.translation() = Eigen::Vector3f(0, 0, 1);  // ground frame: sensor 1 m above
  const auto g = extractGround(c, c.points, T, GroundExtractParams{});
  ASSERT_TRUE(g.fov.known());
  float l, r;
  g.fov.limitsAt(3, l, r);
  EXPECT_NEAR(l, 30, 1e-3);
  EXPECT_NEAR(r, -30, 1e-3);
}

namespace {

// Ground fan with an open shadow starting at `bottom` (bearing b, +-1.5 deg)
// and, inside it, a vertical object at `objRange` rising from 0.3 m to `top`.
ExtractedGround shadowWithObject(double b, double bottom, double objRange, double top) {
  ExtractedGround g;
  for (double bb = -40; bb <= 40; bb += 0.06) {
    const bool inShadow = std::fabs(bb - b) < 1.5;
    for (double r = 1; r <= 15; r += 0.03) {
      if (inShadow && r > bottom) break;
      g.polar.push_back(static_cast<float>(r), static_cast<float>(bb));
      if (static_cast<int>(r * 100) % 7 == 0) {
        g.samplePolar.push_back(static_cast<float>(r), static_cast<float>(bb));
        g.sampleHeight.push_back(0.f);
      }
    }
    if (std::fabs(bb - b) < 1.2)
      for (double z = 0.3; z < top; z += 0.01) {
        g.samplePolar.push_back(static_cast<float>(objRange), static_cast<float>(bb));
        g.sampleHeight.push_back(static_cast<float>(z));
      }
  }
  return g;
}

const TrunkDetection* near(const Selection& s, double bearing) {
  for (const auto& d : s.detections)
    if (std::fabs(d.bearingDeg - bearing) < 2 && d.trunkPoints > 0) return &d;
  return nullptr;
}

}  // namespace

TEST(TreeSelection, TrunkBehindTallGrassIsFoundBehindTheShadowBottom) {
  // The bottom is the grass's front edge at 5 m; the trunk stands at 6.5 m.
  SelectionParams sp;
  sp.tO = 10;
  const Selection s = runStages(shadowWithObject(10, 5.0, 6.5, 2.0), sp);
  const TrunkDetection* t = near(s, 10);
  ASSERT_NE(t, nullptr);
  EXPECT_TRUE(t->accepted);
  EXPECT_NEAR(t->range, 6.5 + (M_PI / 4) * t->diameter / 2, 0.05);
}

TEST(TreeSelection, ObjectEndingInsideTheTrunkZoneIsNoTrunk) {
  // A bin 0.75 m tall: points in the zone, none at its top (0.80-0.85 m).
  SelectionParams sp;
  sp.tO = 10;
  const Selection bin = runStages(shadowWithObject(-10, 5.0, 5.2, 0.75), sp);
  for (const auto& d : bin.detections)
    if (std::fabs(d.bearingDeg + 10) < 2) {
      EXPECT_FALSE(d.accepted) << d.range;
    }
  const Selection trunk = runStages(shadowWithObject(-10, 5.0, 5.2, 2.0), sp);
  ASSERT_NE(near(trunk, -10), nullptr);
  EXPECT_TRUE(near(trunk, -10)->accepted);
}

// A shrub 1 m tall fills the trunk zone (0.55-0.85 m) like a trunk but ends
// below the band over it (1.0-1.6 m): it is no tree where the view sees that
// band (a taller tree behind it at the same bearing shows it does), and it
// is, as before, with trunk_rise 0 or where the view does not reach so high.
TEST(TreeSelection, AShrubFillingTheTrunkZoneIsNoTreeWhereTheViewSeesAboveIt) {
  SelectionParams sp;
  sp.tO = 10;
  ExtractedGround seen = shadowWithObject(12, 5.0, 5.2, 1.0);
  for (double bb = 11; bb <= 13; bb += 0.06)
    for (double z = 0.3; z < 3.0; z += 0.02) {  // a tree's stem 9 m out, behind the shrub
      seen.samplePolar.push_back(9.f, static_cast<float>(bb));
      seen.sampleHeight.push_back(static_cast<float>(z));
    }
  const Selection s = runStages(seen, sp);
  const TrunkDetection* shrub = near(s, 12);
  ASSERT_NE(shrub, nullptr);
  EXPECT_NEAR(shrub->range, 5.2, 0.3);
  EXPECT_GE(shrub->riseShare, 0.f) << "the band over the shrub is in view";
  EXPECT_LT(shrub->riseShare, 0.25f);
  EXPECT_FALSE(shrub->accepted);
  EXPECT_EQ(shrub->rejectedBy, kRejectedNothingAbove) << rejectionText(shrub->rejectedBy);
  EXPECT_EQ(rejectionKeys(shrub->rejectedBy), std::vector<std::string>{"nothing_above"});

  SelectionParams off = sp;
  off.rise = 0;
  const Selection before = runStages(seen, off);
  const TrunkDetection* asBefore = near(before, 12);
  ASSERT_NE(asBefore, nullptr);
  EXPECT_FLOAT_EQ(asBefore->riseShare, -1.f);
  EXPECT_TRUE(asBefore->accepted);
  EXPECT_EQ(asBefore->rejectedBy, 0);
  EXPECT_EQ(rejectionText(asBefore->rejectedBy), "");

  // Nothing seen above 1 m at that bearing: the band is not asked for.
  const Selection alone = runStages(shadowWithObject(12, 5.0, 5.2, 1.0), sp);
  const TrunkDetection* unseen = near(alone, 12);
  ASSERT_NE(unseen, nullptr);
  EXPECT_FLOAT_EQ(unseen->riseShare, -1.f);
  EXPECT_TRUE(unseen->accepted);

  // A trunk of the same scene rises through the band.
  const Selection tall = runStages(shadowWithObject(12, 5.0, 5.2, 2.0), sp);
  const TrunkDetection* trunk = near(tall, 12);
  ASSERT_NE(trunk, nullptr);
  EXPECT_GE(trunk->riseShare, 1.f);
  EXPECT_TRUE(trunk->accepted);

  // A trunk 1 m tall under a leafy crown: the crown's front, 1.5 m nearer the
  // sensor, hides the stem above the zone and stands over it.
  ExtractedGround crowned = shadowWithObject(12, 5.0, 5.2, 1.0);
  for (double bb = 0; bb <= 24; bb += 0.06)
    for (double z = 1.0; z < 2.4; z += 0.02) {
      crowned.samplePolar.push_back(3.7f, static_cast<float>(bb));
      crowned.sampleHeight.push_back(static_cast<float>(z));
    }
  const Selection crownedSelection = runStages(crowned, sp);
  const TrunkDetection* underCrown = near(crownedSelection, 12);
  ASSERT_NE(underCrown, nullptr);
  EXPECT_GE(underCrown->riseShare, 0.25f);
  EXPECT_TRUE(underCrown->accepted);
}

// A rejected candidate says which tests it failed, each one; an accepted one
// failed none. T_O above every score turns the trunk down by its score alone;
// a maximum diameter below the trunk's adds that test.
TEST(TreeSelection, ARejectedCandidateNamesEveryTestItFailed) {
  SelectionParams sp;
  sp.tO = 10;
  const ExtractedGround scene = shadowWithObject(12, 5.0, 5.2, 2.0);
  const Selection found = runStages(scene, sp);
  ASSERT_NE(near(found, 12), nullptr);
  for (const auto& d : found.detections) EXPECT_EQ(d.accepted, d.rejectedBy == 0);
  EXPECT_EQ(near(found, 12)->rejectedBy, 0);

  sp.tO = 1e6;
  const Selection scored = runStages(scene, sp);
  const TrunkDetection* low = near(scored, 12);
  ASSERT_NE(low, nullptr);
  EXPECT_FALSE(low->accepted);
  EXPECT_EQ(low->rejectedBy, kRejectedScore);
  EXPECT_NE(rejectionText(low->rejectedBy).find("T_O"), std::string::npos);

  sp.maxDiameter = 0.05;
  const Selection both = runStages(scene, sp);
  const TrunkDetection* thick = near(both, 12);
  ASSERT_NE(thick, nullptr);
  EXPECT_EQ(thick->rejectedBy, kRejectedScore | kRejectedThick);
  EXPECT_EQ(rejectionKeys(thick->rejectedBy), (std::vector<std::string>{"score", "too_thick"}));
}
