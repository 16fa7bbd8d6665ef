// The dataset scorer: the same scores as the core batch, each frame's cache
// reused across parameter changes, stale results dropped, annotation edits
// re-scored without re-running the pipeline, a broken frame left out.
#include <gtest/gtest.h>

#include "widgets/test_app.h"
#include "widgets/test_scenes.h"

#include <QSignalSpy>
#include <QTest>

#include "common/dataset_scorer.h"
#include "framework/cloud.h"
#include "synth/orchard_scene.h"
#include "registry/pipelines.h"
#include "trunks/trunk_batch.h"
#include "trunks/trunk_interface.h"
#include "trunks/trunk_pipeline.h"

using namespace orchard;
using orchard::gui::DatasetScore;
using orchard::gui::DatasetScorer;

namespace {

using orchard::gui::testing::ensureApp;

constexpr int kTimeoutMs = 120000;

const std::vector<trunks::TrunkBatchInput>& dataset() { return orchard::gui::testing::smallDataset(); }

void settle(DatasetScorer& s) {
  for (int i = 0; i < kTimeoutMs / 10 && s.busy(); ++i) QTest::qWait(10);
  QTest::qWait(30);  // let any queued result be delivered
}

DatasetScore lastOf(const QSignalSpy& spy) { return spy.last().at(0).value<DatasetScore>(); }

// The scorer's evaluations are the trunk pipeline's own.
const TrunkEvaluation& ev(const std::optional<Evaluation>& e) { return std::any_cast<const TrunkEvaluation&>(*e); }

// Which stages a frame's run took from the cache (its results' "stages").
std::vector<bool> reused(const nlohmann::json& results) {
  std::vector<bool> out;
  for (const auto& st : results["stages"]) out.push_back(st["reused"].get<bool>());
  return out;
}

class ScorerTest : public ::testing::Test {
 protected:
  void SetUp() override {
    ensureApp();
    scorer = std::make_unique<DatasetScorer>(pipelineById("trunks"));
    scorer->setInputs(trunks::trunkFrameSet(dataset()));
    params = trunks::trunkPipeline().defaultParams();
  }
  DatasetScore scoreNow(const ParamSet& p) {
    QSignalSpy scored(scorer.get(), &DatasetScorer::scored);
    scorer->scoreNow(p);
    EXPECT_TRUE(scored.wait(kTimeoutMs));
    settle(*scorer);
    EXPECT_EQ(scored.count(), 1);
    return scored.isEmpty() ? DatasetScore{} : lastOf(scored);
  }
  std::unique_ptr<DatasetScorer> scorer;
  ParamSet params;
};

void expectSameCounts(const TrunkEvaluation& a, const TrunkEvaluation& b) {
  ASSERT_EQ(a.bands.size(), b.bands.size());
  for (std::size_t i = 0; i < a.bands.size(); ++i) {
    SCOPED_TRACE(a.bands[i].name);
    EXPECT_EQ(a.bands[i].truths, b.bands[i].truths);
    EXPECT_EQ(a.bands[i].matchedTruths, b.bands[i].matchedTruths);
    EXPECT_EQ(a.bands[i].detections, b.bands[i].detections);
    EXPECT_EQ(a.bands[i].truePositives, b.bands[i].truePositives);
  }
  EXPECT_EQ(a.errors.size(), b.errors.size());
}

}  // namespace

TEST_F(ScorerTest, ScoresLikeTheCoreBatch) {
  const DatasetScore s = scoreNow(params);
  const auto batch = trunks::runTrunkBatch(dataset(), params, 1, {});
  ASSERT_TRUE(s.total);
  ASSERT_TRUE(batch.total);
  expectSameCounts(ev(s.total), *batch.total);
  EXPECT_EQ(s.annotatedFrames, 2);
  ASSERT_EQ(s.perFrame.size(), 2u);
  ASSERT_EQ(s.results.size(), 2u);
  for (std::size_t i = 0; i < 2; ++i) {
    ASSERT_TRUE(s.perFrame[i]);
    expectSameCounts(ev(s.perFrame[i]), *batch.frames[i].evaluation);
    EXPECT_TRUE(s.frameErrors[i].isEmpty());
  }
  EXPECT_FALSE(s.rescoredOnly);
  EXPECT_EQ(s.generation, scorer->generation());
  EXPECT_GT(s.ms, 0);
  EXPECT_GT(ev(s.total).bands.back().truths, 0);
}

TEST_F(ScorerTest, ASelectionParameterChangeReusesEveryFramesUpstreamStages) {
  const DatasetScore first = scoreNow(params);
  for (const auto& r : first.results) EXPECT_FALSE(reused(r).front());
  params.set("t_o", 400);
  const DatasetScore second = scoreNow(params);
  const int stage = trunks::trunkPipeline().stageOf("t_o");
  ASSERT_EQ(second.results.size(), 2u);
  for (const auto& r : second.results) {
    const auto flags = reused(r);
    for (int i = 0; i < stage; ++i) EXPECT_TRUE(flags[static_cast<std::size_t>(i)]) << i;
    EXPECT_FALSE(flags[static_cast<std::size_t>(stage)]);
  }
  EXPECT_DOUBLE_EQ(second.params.value("t_o"), 400);
}

TEST_F(ScorerTest, OnlyTheNewestRequestIsDelivered) {
  scoreNow(params);
  ParamSet a = params, b = params;
  a.set("mu_n", 0.04);
  b.set("mu_n", 0.06);
  QSignalSpy scored(scorer.get(), &DatasetScorer::scored);
  const int runs = scorer->runCount(), discarded = scorer->discardedCount();
  scorer->scoreNow(a);  // starts, or is cancelled before it does...
  scorer->scoreNow(b);  // ...and its result never arrives
  ASSERT_TRUE(scored.wait(kTimeoutMs));
  settle(*scorer);
  EXPECT_EQ(scored.count(), 1);
  EXPECT_EQ(scorer->runCount(), runs + 2);
  EXPECT_EQ(scorer->discardedCount(), discarded + 1);
  EXPECT_EQ(lastOf(scored).generation, scorer->generation());
  EXPECT_DOUBLE_EQ(lastOf(scored).params.value("mu_n"), 0.06);

  // Debounced requests in quick succession: one run, with the last values.
  scored.clear();
  scorer->setDebounceMs(60);
  const int runs2 = scorer->runCount();
  for (double t : {300.0, 350.0, 450.0}) {
    b.set("t_o", t);
    scorer->requestScore(b);
  }
  EXPECT_EQ(scorer->runCount(), runs2) << "ran before the debounce elapsed";
  ASSERT_TRUE(scored.wait(kTimeoutMs));
  settle(*scorer);
  EXPECT_EQ(scored.count(), 1);
  EXPECT_EQ(scorer->runCount(), runs2 + 1);
  EXPECT_DOUBLE_EQ(lastOf(scored).params.value("t_o"), 450);
}

TEST_F(ScorerTest, AnAnnotationEditRescoresWithoutRerunningThePipeline) {
  const DatasetScore before = scoreNow(params);
  ASSERT_TRUE(before.perFrame[0]);
  FrameTruth edited = *dataset()[0].truth;
  ASSERT_FALSE(edited.trunks.empty());
  // The reviewer adds a trunk where nothing is: one more truth, one more miss.
  edited.trunks.push_back({1.0, 30.0, 0.4, true});
  QSignalSpy scored(scorer.get(), &DatasetScorer::scored);
  const int runs = scorer->runCount();
  scorer->updateTruth(0, edited);
  ASSERT_TRUE(scored.wait(kTimeoutMs));
  settle(*scorer);
  ASSERT_EQ(scored.count(), 1);
  const DatasetScore after = lastOf(scored);
  EXPECT_TRUE(after.rescoredOnly);
  EXPECT_TRUE(after.results.empty());
  EXPECT_EQ(scorer->runCount(), runs);
  ASSERT_TRUE(after.total);
  EXPECT_EQ(ev(after.total).bands.back().truths, ev(before.total).bands.back().truths + 1);
  EXPECT_EQ(ev(after.total).bands.back().matchedTruths, ev(before.total).bands.back().matchedTruths);
  // The same detections: as many true and false detections as before.
  EXPECT_EQ(ev(after.total).bands.back().detections, ev(before.total).bands.back().detections);

  // Unannotating a frame leaves it out of the total; the next run keeps the edit.
  scored.clear();
  scorer->updateTruth(1, std::nullopt);
  ASSERT_TRUE(scored.wait(kTimeoutMs));
  settle(*scorer);
  EXPECT_EQ(lastOf(scored).annotatedFrames, 1);
  EXPECT_FALSE(lastOf(scored).perFrame[1]);
  params.set("t_o", 250);
  const DatasetScore rerun = scoreNow(params);
  EXPECT_EQ(rerun.annotatedFrames, 1);
  EXPECT_EQ(ev(rerun.perFrame[0]).bands.back().truths, ev(after.perFrame[0]).bands.back().truths);

  // A bad index is reported, not a crash.
  QSignalSpy failed(scorer.get(), &DatasetScorer::failed);
  scorer->updateTruth(7, std::nullopt);
  EXPECT_EQ(failed.count(), 1);
}

TEST_F(ScorerTest, AFrameThatFailsIsLeftOutAndNamed) {
  auto inputs = dataset();
  auto broken = std::make_shared<PointCloud>();
  broken->points.assign(50, Eigen::Vector3f(1, 2, 3));  // no ground plane in 50 equal points
  broken->setUnorganized();
  inputs.push_back({"broken.pcd", broken, FrameTruth{}});
  scorer->setInputs(trunks::trunkFrameSet(inputs));
  QSignalSpy failed(scorer.get(), &DatasetScorer::failed);
  const DatasetScore s = scoreNow(params);
  ASSERT_EQ(s.frameErrors.size(), 3u);
  EXPECT_TRUE(s.frameErrors[2].contains("broken.pcd")) << s.frameErrors[2].toStdString();
  EXPECT_FALSE(s.perFrame[2]);
  EXPECT_EQ(s.annotatedFrames, 2);
  ASSERT_GE(failed.count(), 1);
  EXPECT_TRUE(failed.last().at(0).toString().contains("broken.pcd"));
}
