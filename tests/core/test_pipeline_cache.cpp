#include <gtest/gtest.h>

#include <cmath>

#include "framework/errors.h"
#include "framework/pipeline.h"

using namespace orchard;

namespace {

struct CountingFrame {
  StageCache cache;
  int input = 1;
  int a = 0, b = 0, c = 0;
  int runsA = 0, runsB = 0, runsC = 0;
};

Pipeline<CountingFrame> makePipeline() {
  using F = CountingFrame;
  return Pipeline<F>("test", {
      {"a", "A", {ParamSpec::integer("pa", "pa", 1, 0, 100, "", "h")},
       [](StageContext& c, F& f) { ++f.runsA; f.a = f.input * static_cast<int>(c.params.integer("pa")); }},
      {"b", "B", {ParamSpec::integer("pb", "pb", 2, 0, 100, "", "h")},
       [](StageContext& c, F& f) { ++f.runsB; f.b = f.a + static_cast<int>(c.params.integer("pb")); }},
      {"c", "C", {ParamSpec::integer("pc", "pc", 3, 0, 100, "", "h")},
       [](StageContext& c, F& f) {
         ++f.runsC;
         c.cancel.check();
         f.c = f.b * static_cast<int>(c.params.integer("pc"));
       }},
  });
}

}  // namespace

TEST(PipelineCache, ChangingAParameterRerunsOnlyItsStageAndDownstream) {
  const auto pipeline = makePipeline();
  ParamSet p = pipeline.defaultParams();
  CountingFrame f;
  auto r = pipeline.run(p, f);
  EXPECT_EQ(r.firstRecomputed, 0);
  EXPECT_EQ(f.c, (1 + 2) * 3);
  p.set("pc", 4);
  r = pipeline.run(p, f);
  EXPECT_EQ(r.firstRecomputed, 2);
  EXPECT_EQ(f.runsA, 1);
  EXPECT_EQ(f.runsB, 1);
  EXPECT_EQ(f.runsC, 2);
  EXPECT_TRUE(r.stages[0].reused);
  EXPECT_FALSE(r.stages[2].reused);
  p.set("pb", 5);
  r = pipeline.run(p, f);
  EXPECT_EQ(r.firstRecomputed, 1);
  EXPECT_EQ(f.runsA, 1);
  EXPECT_EQ(f.runsB, 2);
  EXPECT_EQ(f.c, (1 + 5) * 4);
  r = pipeline.run(p, f);
  EXPECT_EQ(r.firstRecomputed, -1);  // nothing changed
  EXPECT_EQ(pipeline.stageOf("pb"), 1);
}

TEST(PipelineCache, NewInputRerunsEverything) {
  const auto pipeline = makePipeline();
  const ParamSet p = pipeline.defaultParams();
  CountingFrame f;
  pipeline.run(p, f);
  f.input = 10;
  f.cache.inputChanged();
  const auto r = pipeline.run(p, f);
  EXPECT_EQ(r.firstRecomputed, 0);
  EXPECT_EQ(f.c, (10 + 2) * 3);
}

TEST(PipelineCache, CancelledStageIsInvalidatedAndRerunLater) {
  const auto pipeline = makePipeline();
  ParamSet p = pipeline.defaultParams();
  CountingFrame f;
  pipeline.run(p, f);
  p.set("pc", 7);
  CancelToken token;
  token.cancel();
  EXPECT_THROW(pipeline.run(p, f, token), Cancelled);
  const auto r = pipeline.run(p, f);
  EXPECT_EQ(r.firstRecomputed, 2);
  EXPECT_EQ(f.c, 3 * 7);
}

TEST(PipelineCache, StageCannotReadADownstreamParameter) {
  using F = CountingFrame;
  Pipeline<F> bad("bad", {{"a", "A", {ParamSpec::integer("pa", "pa", 1, 0, 9, "", "h")},
                           [](StageContext& c, F&) { (void)c.params.integer("pb"); }},
                          {"b", "B", {ParamSpec::integer("pb", "pb", 1, 0, 9, "", "h")}, [](StageContext&, F&) {}}});
  F f;
  EXPECT_THROW(bad.run(bad.defaultParams(), f), ParamError);
}

// Timing runs (`--repeat`, benchmarks' batches): every repeat runs every
// stage from scratch, and the report carries medians.
TEST(PipelineCache, RepeatedRunsRecomputeEverythingAndReportMedians) {
  const auto pipeline = makePipeline();
  const ParamSet p = pipeline.defaultParams();
  CountingFrame f;
  pipeline.run(p, f);  // a warm cache must not be reused by timing runs
  const RepeatedRun r = pipeline.runRepeated(p, f, 3);
  EXPECT_EQ(r.repeat, 3);
  EXPECT_EQ(f.runsA, 4);
  EXPECT_EQ(f.runsC, 4);
  EXPECT_EQ(r.report.firstRecomputed, 0);
  ASSERT_EQ(r.report.stages.size(), 3u);
  EXPECT_GE(r.medianTotalMs, 0.0);
  EXPECT_EQ(pipeline.runRepeated(p, f, 0).repeat, 1);  // at least once
  EXPECT_DOUBLE_EQ(medianOf({3, 1, 2}), 2);
  EXPECT_DOUBLE_EQ(medianOf({4, 1, 2, 3}), 2.5);
  EXPECT_TRUE(std::isnan(medianOf({})));
}
