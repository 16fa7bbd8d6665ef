// Parameter sweeps: ranges parse strictly, values outside a parameter's range
// are refused, and raising T_O can only remove accepted trees (recall never
// rises), with the upstream stages served from each frame's cache.
#include <gtest/gtest.h>

#include "framework/errors.h"
#include "synth/orchard_scene.h"
#include "trunks/trunk_sweep.h"

using namespace orchard;
using namespace orchard::trunks;

TEST(TrunkSweep, RangesParseStrictly) {
  const auto r = SweepRange::parse("100:300:50");
  EXPECT_EQ(r.values(), (std::vector<double>{100, 150, 200, 250, 300}));
  EXPECT_EQ(SweepRange::parse("0.1:0.3:0.1").values().size(), 3u);
  for (const char* bad : {"1:2", "1:2:0", "3:1:1", "a:b:c", "1:2:1x", "0:1e9:1"})
    EXPECT_THROW(SweepRange::parse(bad), ParamError) << bad;
}

TEST(TrunkSweep, RaisingTheOccupancyThresholdNeverRaisesRecall) {
  std::vector<TrunkBatchInput> inputs;
  for (double yaw : {0.0, 90.0}) {
    OrchardSceneOptions o;
    o.cameraYawDeg = yaw;
    o.camera.width = 640;
    o.camera.height = 360;
    SyntheticFrame f = renderOrchard(o);
    inputs.push_back({"synthetic", std::make_shared<PointCloud>(std::move(f.cloud)), f.truth});
  }
  const ParamSet params = trunkPipeline().defaultParams();
  const auto points = sweepTrunks(inputs, params, "t_o", SweepRange::parse("0:3000:500"), TrunkEvalOptions{});
  ASSERT_EQ(points.size(), 7u);
  int previousTp = 1 << 30;
  for (const auto& p : points) {
    const BandCounts& total = p.evaluation.bands.back();
    EXPECT_LE(total.truePositives, previousTp) << "t_o = " << p.value;
    previousTp = total.truePositives;
  }
  EXPECT_GT(points.front().evaluation.bands.back().truePositives, 0);
  EXPECT_EQ(points.back().evaluation.bands.back().truePositives, 0);  // nothing scores above 3000 here
  const std::string csv = sweepCsv("t_o", points);
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 8);
  EXPECT_EQ(csv.rfind("t_o,0-5 m precision", 0), 0u) << csv;
  EXPECT_THROW(sweepTrunks(inputs, params, "t_o", SweepRange::parse("0:200000:100000"), TrunkEvalOptions{}),
               ParamError);
  EXPECT_THROW(sweepTrunks(inputs, params, "no_such_key", SweepRange::parse("0:1:1"), TrunkEvalOptions{}),
               ParamError);
}
