// The stem map of a plot scan: stems of known place and diameter on sloping,
// bumpy ground, scanned from every side with noise, beside a shrub and a
// wall, are found within 2 cm (diameters within 1.5 cm) and nothing else is.
#include <gtest/gtest.h>

#include <cmath>

#include "forestry/stem_map.h"
#include "framework/errors.h"
#include "synth/stem_plot.h"

using namespace orchard;
using namespace orchard::forestry;

namespace {

PointCloud plot(const std::vector<PlotStem>& stems, std::uint64_t seed) {
  StemPlotOptions o;
  o.stems = stems;
  o.seed = seed;
  return renderStemPlot(o);
}

}  // namespace

TEST(StemMap, FindsEveryStemOnSlopingGroundAndNothingElse) {
  const std::vector<PlotStem> stems = StemPlotOptions{}.stems;
  const StemMap map = mapStems(plot(stems, 3));
  ASSERT_EQ(map.stems.size(), stems.size()) << map.sections << " sections, " << map.rejected << " rejected";
  EXPECT_GE(map.rejected, 1) << "the shrub or the wall is a section without a stem";
  for (const PlotStem& t : stems) {
    const Stem* found = nullptr;
    for (const Stem& s : map.stems)
      if (std::hypot(s.x - t.x, s.y - t.y) < 0.1) found = &s;
    ASSERT_NE(found, nullptr) << "stem at " << t.x << ", " << t.y;
    EXPECT_LT(std::hypot(found->x - t.x, found->y - t.y), 0.02);
    EXPECT_NEAR(found->diameter, t.diameter, 0.015);  // breast height of a tapering stem
    // The slice needs the ground to a decimetre; the stem's own base points
    // in its ground cell lift it a few centimetres.
    EXPECT_NEAR(found->z, stemPlotGround(t.x, t.y), 0.1);
    EXPECT_EQ(found->octants, 8);
  }
  const FrameTruth truth = stemMapTruth(map, "plot.pcd");
  EXPECT_EQ(truth.trunks.size(), stems.size());
  EXPECT_NE(truth.source.find("plot.pcd"), std::string::npos);
  EXPECT_NE(truth.source.find("1.00-1.60"), std::string::npos) << truth.source;
}

TEST(StemMap, AStemScannedFromOneSideIsStillFoundAndTheSameSeedGivesTheSameMap) {
  PointCloud c = plot({{4, 4, 0.3}}, 5);
  // Keep only the stem's west half (one scanner station).
  PointCloud half;
  for (const auto& p : c.points)
    if (!(std::hypot(p.x() - 4, p.y() - 4) < 0.3 && p.x() > 4)) half.points.push_back(p);
  half.setUnorganized();
  const StemMap a = mapStems(half), b = mapStems(half);
  ASSERT_EQ(a.stems.size(), 1u);
  EXPECT_LT(std::hypot(a.stems[0].x - 4, a.stems[0].y - 4), 0.03);
  EXPECT_NEAR(a.stems[0].diameter, 0.3, 0.03);
  EXPECT_GE(a.stems[0].octants, 4);
  EXPECT_LE(a.stems[0].octants, 5);
  EXPECT_EQ(a.stems[0].x, b.stems[0].x);
  EXPECT_EQ(a.stems[0].diameter, b.stems[0].diameter);
}

TEST(StemMap, RefusesTooFewPointsAndBadOptions) {
  PointCloud tiny;
  tiny.points.assign(10, Eigen::Vector3f(0, 0, 0));
  EXPECT_THROW(mapStems(tiny), Error);
  StemMapOptions o;
  o.sliceHigh = 0.5;  // below the low edge
  EXPECT_THROW(mapStems(plot({{4, 4, 0.3}}, 1), o), Error);
}
