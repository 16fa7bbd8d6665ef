// The apple pipeline end to end on synthetic RGB-D frames: stage outputs kept
// in the frame, detections where the fruits are, seeds, the cache, errors.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "core/apples/apple_scene.h"
#include "apples/apple_batch.h"
#include "apples/apple_pipeline.h"
#include "framework/builtin_presets.h"
#include "framework/errors.h"

using namespace orchard;
using namespace orchard::apples;
using orchard::testing::renderScene;
using orchard::testing::SceneOptions;
using orchard::testing::SceneSphere;

namespace {

// Seven apples at about 1 m, two of them touching, one behind the far limit,
// plus a green "apple" the colour filter must ignore.
std::vector<SceneSphere> orchardScene() {
  return {{{-0.20, -0.10, 1.00}, 0.036}, {{-0.05, -0.12, 1.05}, 0.034}, {{0.10, -0.10, 0.98}, 0.038},
          {{-0.15, 0.08, 1.02}, 0.035},  {{-0.084, 0.08, 1.02}, 0.035},  // a pair pressed together (4 mm)
          {{0.15, 0.10, 0.95}, 0.037},   {{0.05, 0.02, 2.4}, 0.035},    // far row: distance filter
          {{0.22, -0.02, 1.0}, 0.035, cv::Vec3b(40, 160, 60)}};         // green
}

AppleTruthList truthOf(const std::vector<SceneSphere>& s, double zMax) {
  AppleTruthList t;
  for (const auto& x : s) {
    if (x.centre.z() > zMax || x.bgr[1] > x.bgr[2]) continue;
    AppleTruth a;
    a.centre = x.centre;
    a.diameter = 2 * x.radius;
    a.visibility = AppleVisibility::Full;
    t.push_back(a);
  }
  return t;
}

}  // namespace

TEST(ApplePipeline, FindsTheApplesOfASyntheticFrame) {
  SceneOptions o;
  o.f = 1000;  // 1 mm pixels at 1 m: the touching pair forms one Euclidean cluster
  o.depthNoise = 0.0005;
  o.backgroundZ = 2.6;  // leaves behind the far apple
  const auto scene = orchardScene();
  AppleFrame f;
  f.setRgbd(renderScene(scene, o));
  const ParamSet params = applePipeline().defaultParams();
  const RunReport r = applePipeline().run(params, f);
  ASSERT_EQ(r.stages.size(), 7u);
  // Stage products are kept and nested: P_r within P_d, clusters within P_r.
  EXPECT_LT(f.distanceKept.size(), f.cloud->size());  // the far apple is dropped
  EXPECT_LT(f.colorKept.size(), f.distanceKept.size());
  EXPECT_EQ(f.clusterDiameters.size(), f.clusters.size());
  EXPECT_EQ(f.spheres.size(), f.appleClusters.size());
  ASSERT_EQ(f.clusters.size(), 5u);  // the pressed pair is one Euclidean cluster...
  EXPECT_GE(f.clusterDiameters[0], params.real("d_max"));
  EXPECT_EQ(f.circles.size(), 2u);  // ...that the Hough transform splits
  EXPECT_EQ(f.appleClusters.size(), 6u);
  const AppleEvaluation e = evaluateApples(detectedApples(f), truthOf(scene, params.real("z_max")));
  EXPECT_EQ(e.all().truths, 6);
  EXPECT_EQ(e.all().truePositives, 6) << appleEvaluationMarkdown(e, "");
  EXPECT_EQ(e.falsePositives, 0) << appleEvaluationMarkdown(e, "");
  for (double dd : e.all().dd) EXPECT_LT(std::fabs(dd), 0.006);
  for (double dz : e.all().dz) EXPECT_LT(std::fabs(dz), 0.006);
  // The literal merge rule (every pair, no margin) joins the two pieces again
  // (their spheres overlap by 4 mm).
  ParamSet literal = params;
  literal.set("merge_split_pieces", true);
  literal.set("merge_margin", 0.0);
  applePipeline().run(literal, f);
  EXPECT_EQ(f.apples.size(), 5u);
  applePipeline().run(params, f);
  // Pixels are the projected centres.
  for (const auto& a : f.apples) {
    const Eigen::Vector2d uv = f.intrinsics->project(a.centre);
    EXPECT_NEAR(a.u, uv.x(), 1e-9);
  }
}

TEST(ApplePipeline, SeedCacheAndResultsJson) {
  SceneOptions o;
  o.depthNoise = 0.001;
  AppleFrame f;
  f.setRgbd(renderScene(orchardScene(), o));
  ParamSet params = applePipeline().defaultParams();
  applePipeline().run(params, f);
  const auto first = f.apples;
  // A merge parameter re-runs only the merge stage.
  params.set("merge_margin", 0.001);
  RunReport r = applePipeline().run(params, f);
  EXPECT_EQ(r.firstRecomputed, 5);
  params.set("seed", 7);
  r = applePipeline().run(params, f);
  EXPECT_EQ(r.firstRecomputed, 4);
  EXPECT_EQ(applePipeline().stageOf("color_c11"), 1);
  // Same seed, same apples.
  params.set("seed", 1);
  params.set("merge_margin", applePipeline().defaultParams().real("merge_margin"));
  AppleFrame g;
  g.setRgbd(f.rgbd);
  applePipeline().run(params, g);
  ASSERT_EQ(g.apples.size(), first.size());
  for (std::size_t i = 0; i < first.size(); ++i) EXPECT_EQ(g.apples[i].centre, first[i].centre);

  const nlohmann::json j = appleResultsJson(g, r);
  ASSERT_EQ(j["apples"].size(), g.apples.size());
  for (const auto& a : j["apples"])
    for (const char* k : {"x", "y", "z", "diameter", "u", "v"}) EXPECT_TRUE(a.contains(k)) << k;
  for (const char* s : {"distance", "colour", "clusters", "hough", "ransac", "merge", "diameter", "total"})
    EXPECT_TRUE(j["timings_ms"].contains(s)) << s;
}

TEST(ApplePipeline, OrganizedCloudWithoutImagesGetsItsIntrinsicsAndTheSameApples) {
  SceneOptions o;
  o.depthNoise = 0.0007;
  const auto frame = renderScene(orchardScene(), o);
  AppleFrame a, b;
  a.setRgbd(frame);
  b.setCloud(a.cloud);
  ASSERT_TRUE(b.intrinsics.has_value());
  const ParamSet params = applePipeline().defaultParams();
  applePipeline().run(params, a);
  applePipeline().run(params, b);
  EXPECT_EQ(a.clusters, b.clusters);
  ASSERT_EQ(a.apples.size(), b.apples.size());
  for (std::size_t i = 0; i < a.apples.size(); ++i) EXPECT_NEAR(a.apples[i].diameter, b.apples[i].diameter, 1e-6);
}

TEST(ApplePipeline, BadInputIsAnErrorNotACrash) {
  AppleFrame f;
  f.setCloud(std::make_shared<PointCloud>());
  EXPECT_THROW(applePipeline().run(applePipeline().defaultParams(), f), Error);
  PointCloud grey;
  grey.points = {{0, 0, 1}, {0, 0, 1.001f}};
  grey.setUnorganized();  // no colour
  f.setCloud(std::make_shared<PointCloud>(grey));
  EXPECT_THROW(applePipeline().run(applePipeline().defaultParams(), f), Error);
  ParamSet p = applePipeline().defaultParams();
  p.set("fruit_min", 0.2);  // above fruit_max
  SceneOptions o;
  AppleFrame g;
  g.setRgbd(renderScene(orchardScene(), o));
  EXPECT_THROW(applePipeline().run(p, g), ParamError);
}

TEST(ApplePipeline, PaperPresetAndBatch) {
  ParamSet p = applePipeline().defaultParams();
  applyPreset(p, "apples", "paper");
  EXPECT_TRUE(p.flag("merge_split_pieces"));
  SceneOptions o;
  o.depthNoise = 0.0007;
  const auto scene = orchardScene();
  AppleBatchInput in;
  in.name = "synthetic";
  in.frame.rgbd = renderScene(scene, o);
  in.truth = truthOf(scene, 2.0);
  const AppleBatchResult r = runAppleBatch({in, in}, applePipeline().defaultParams(), 2, AppleEvalOptions{});
  ASSERT_EQ(r.frames.size(), 2u);
  ASSERT_TRUE(r.total.has_value());
  EXPECT_EQ(r.total->frames, 2);
  EXPECT_EQ(r.total->all().truths, 12);
  const nlohmann::json j = r.toJson();
  EXPECT_EQ(j["frames"][0]["repeat"], 2);
  EXPECT_TRUE(j["frames"][0].contains("evaluation"));
  EXPECT_TRUE(j.contains("evaluation"));
}
