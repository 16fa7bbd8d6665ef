// --threads N: the trunk pipeline's stages split their passes over worker
// threads, and every stage's output is the same, to the bit, on 1, 2, 3 and 4
// threads, for an organized cloud and for its NaN-free, shuffled form (the
// parts then fall elsewhere in the scene). Seeds 7301-7302: not used
// elsewhere.
#include <gtest/gtest.h>

#include <opencv2/core.hpp>

#include "core/cloud_forms.h"
#include "framework/worker_threads.h"
#include "synth/orchard_scene.h"
#include "trunks/trunk_pipeline.h"

using namespace orchard;

namespace {

trunks::TrunkFrame runOn(const PointCloud& cloud, int threads) {
  const ScopedWorkerThreads scope(threads);
  trunks::TrunkFrame frame;
  frame.setCloud(std::make_shared<PointCloud>(cloud));
  trunks::trunkPipeline().run(trunks::trunkPipeline().defaultParams(), frame);
  return frame;
}

bool same(const cv::Mat& a, const cv::Mat& b) {
  return a.size() == b.size() && a.type() == b.type() && (a.empty() || cv::countNonZero(a != b) == 0);
}

// Every stage's output of `b` against `a`'s, exactly.
void expectSameStages(const trunks::TrunkFrame& a, const trunks::TrunkFrame& b, const std::string& what) {
  SCOPED_TRACE(what);
  EXPECT_EQ(a.finitePoints, b.finitePoints);
  EXPECT_EQ(a.sample, b.sample);
  EXPECT_EQ(a.sampleDraw, b.sampleDraw);
  EXPECT_EQ(a.plane.normal, b.plane.normal);
  EXPECT_EQ(a.plane.d, b.plane.d);
  EXPECT_EQ(a.plane.rms, b.plane.rms);
  EXPECT_EQ(a.ground.indices, b.ground.indices);
  EXPECT_EQ(a.ground.polar.range, b.ground.polar.range);
  EXPECT_EQ(a.ground.polar.bearing, b.ground.polar.bearing);
  EXPECT_EQ(a.ground.samplePolar.range, b.ground.samplePolar.range);
  EXPECT_EQ(a.ground.samplePolar.bearing, b.ground.samplePolar.bearing);
  EXPECT_EQ(a.ground.sampleHeight, b.ground.sampleHeight);
  EXPECT_EQ(a.sampling.measuredDeg, b.sampling.measuredDeg);
  EXPECT_EQ(a.sampling.cameraDeg, b.sampling.cameraDeg);
  EXPECT_EQ(a.sampling.leafDegM, b.sampling.leafDegM);
  ASSERT_EQ(a.polar.size(), b.polar.size());
  for (std::size_t i = 0; i < a.polar.size(); ++i) {
    EXPECT_TRUE(same(a.polar[i].counts, b.polar[i].counts)) << "I_" << i + 1;
    EXPECT_TRUE(same(a.polar[i].occupied, b.polar[i].occupied)) << "I_" << i + 1;
    EXPECT_EQ(a.polar[i].filledPixels, b.polar[i].filledPixels);
  }
  ASSERT_EQ(a.concavity.size(), b.concavity.size());
  for (std::size_t i = 0; i < a.concavity.size(); ++i)
    EXPECT_EQ(a.concavity[i].coins.size(), b.concavity[i].coins.size());
  ASSERT_EQ(a.selection.detections.size(), b.selection.detections.size());
  for (std::size_t i = 0; i < a.selection.detections.size(); ++i) {
    const auto &p = a.selection.detections[i], &q = b.selection.detections[i];
    EXPECT_EQ(p.x, q.x);
    EXPECT_EQ(p.y, q.y);
    EXPECT_EQ(p.score, q.score);
    EXPECT_EQ(p.accepted, q.accepted);
  }
}

}  // namespace

TEST(TrunkThreads, EveryStageGivesTheSameOutputOnAnyNumberOfThreads) {
  for (std::uint64_t seed : {7301u, 7302u}) {
    OrchardSceneOptions o;
    o.seed = seed;
    o.cameraYawDeg = seed == 7302u ? 30.0 : 0.0;
    const PointCloud organized = renderOrchard(o).cloud;
    const PointCloud shuffled = test::shuffledPoints(organized, seed, false);
    for (const auto& [name, cloud] : {std::pair{"organized", &organized}, std::pair{"shuffled", &shuffled}}) {
      const trunks::TrunkFrame one = runOn(*cloud, 1);
      ASSERT_FALSE(one.selection.detections.empty()) << "a scene without detections tests little";
      for (int threads : {2, 3, 4})
        expectSameStages(one, runOn(*cloud, threads),
                         "seed " + std::to_string(seed) + ", " + name + ", " + std::to_string(threads) + " threads");
    }
  }
}
