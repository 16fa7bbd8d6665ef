// The polar images end at the sensor's reach: where the cloud's ground ends
// before max_range (a range limit), and nowhere else.
#include <gtest/gtest.h>

#include <random>

#include "synth/orchard_scene.h"
#include "synth/sensor_presets.h"
#include "trunks/polar_images.h"
#include "trunks/trunk_pipeline.h"

using namespace orchard;

namespace {

trunks::PolarPoints groundTo(double reach, std::size_t n, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<float> r(0.5f, static_cast<float>(reach)), b(-40.f, 40.f);
  trunks::PolarPoints p;
  for (std::size_t i = 0; i < n; ++i) p.push_back(r(rng), b(rng));
  return p;
}

double imageRange(const trunks::TrunkFrame& f) {
  const auto& g = f.polar.back().geometry;
  return g.rows * g.mu;
}

}  // namespace

TEST(TrunkSensorReach, TheGroundsFarEdgeRoundedUpToMu1AndStrayPointsIgnored) {
  EXPECT_DOUBLE_EQ(trunks::groundReach(groundTo(9.8, 50000, 1), 20, 0.5), 10.0);
  EXPECT_DOUBLE_EQ(trunks::groundReach(groundTo(20, 50000, 2), 20, 0.5), 20.0) << "reaching max_range: unchanged";
  EXPECT_DOUBLE_EQ(trunks::groundReach(groundTo(30, 50000, 3), 20, 0.5), 20.0) << "never beyond max_range";
  trunks::PolarPoints p = groundTo(5.3, 50000, 4);
  for (int i = 0; i < 4; ++i) p.push_back(14.0f + i, 0.f);  // noise beyond the limit: under 1 in 10,000
  EXPECT_DOUBLE_EQ(trunks::groundReach(p, 20, 0.5), 5.5);
  EXPECT_DOUBLE_EQ(trunks::groundReach(trunks::PolarPoints{}, 20, 0.5), 20.0) << "no points: nothing to say";
}

// A D435 measures to 10 m: its images end there (the paper preset keeps 20 m);
// the ZED measures to 20 m, so its images are as before.
TEST(TrunkSensorReach, ARangeLimitedSensorsImagesEndAtItsLimit) {
  ParamSet params = trunks::trunkPipeline().defaultParams();
  for (const auto& [sensor, expected] : {std::pair{"d435", 10.0}, std::pair{"zed", 20.0}}) {
    OrchardSceneOptions o;
    o.seed = 7401;
    o.camera = sensorPreset(sensor).camera;
    trunks::TrunkFrame frame;
    frame.setCloud(std::make_shared<PointCloud>(renderOrchard(o).cloud));
    trunks::trunkPipeline().run(params, frame);
    EXPECT_DOUBLE_EQ(imageRange(frame), expected) << sensor;
    ParamSet off = params;
    off.set("sensor_reach", 0);
    frame.cache.inputChanged();
    trunks::trunkPipeline().run(off, frame);
    EXPECT_DOUBLE_EQ(imageRange(frame), 20.0) << sensor << ", sensor_reach off";
  }
}
