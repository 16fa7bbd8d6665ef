// The runner: debounced requests, re-runs that start at the changed
// parameter's stage, and stale results that never reach the GUI.
#include <gtest/gtest.h>

#include "widgets/test_app.h"

#include <QApplication>
#include <QSignalSpy>
#include <QSlider>
#include <QTest>
#include <chrono>
#include <opencv2/core.hpp>
#include <thread>

#include "framework/cloud.h"
#include "common/param_model.h"
#include "common/param_panel.h"
#include "registry/pipelines.h"
#include "trunks/pipeline_runner.h"
#include "synth/orchard_scene.h"
#include "trunks/trunk_pipeline.h"

using namespace orchard;
using orchard::gui::TrunkRunner;
using orchard::gui::TrunkSnapshotPtr;

namespace {

using orchard::gui::testing::ensureApp;

// A small frame (320 x 180 camera) so a full run takes a fraction of a second.
std::shared_ptr<const PointCloud> smallCloud() {
  static const auto cloud = [] {
    OrchardSceneOptions o;
    o.seed = 5;
    o.camera.width = 320;
    o.camera.height = 180;
    return std::make_shared<const PointCloud>(renderOrchard(o).cloud);
  }();
  return cloud;
}

constexpr int kTimeoutMs = 60000;

// Waits for the runner to go idle (all dispatched runs answered).
void settle(TrunkRunner& r) {
  for (int i = 0; i < kTimeoutMs / 10 && r.busy(); ++i) QTest::qWait(10);
  QTest::qWait(30);  // let any queued result be delivered
}

class RunnerTest : public ::testing::Test {
 protected:
  void SetUp() override {
    ensureApp();
    runner = std::make_unique<TrunkRunner>();
    runner->setFrame(smallCloud());
    params = trunks::trunkPipeline().defaultParams();
  }
  // First, complete run; later runs reuse its cache.
  void runOnce() {
    QSignalSpy finished(runner.get(), &TrunkRunner::finished);
    runner->runNow(params);
    ASSERT_TRUE(finished.wait(kTimeoutMs));
    ASSERT_EQ(runner->lastFirstRecomputed(), 0);
  }
  std::unique_ptr<TrunkRunner> runner;
  ParamSet params;
};

}  // namespace

TEST_F(RunnerTest, FirstRunComputesEveryStageAndReturnsASnapshot) {
  QSignalSpy finished(runner.get(), &TrunkRunner::finished);
  runner->runNow(params);
  ASSERT_TRUE(finished.wait(kTimeoutMs));
  const auto snap = finished.at(0).at(0).value<TrunkSnapshotPtr>();
  const auto report = finished.at(0).at(1).value<RunReport>();
  ASSERT_TRUE(snap);
  EXPECT_EQ(report.firstRecomputed, 0);
  EXPECT_EQ(report.stages.size(), trunks::trunkPipeline().stages().size());
  EXPECT_EQ(static_cast<long long>(snap->polar.size()), params.integer("levels"));
  EXPECT_EQ(snap->concavity.size(), snap->polar.size());
  EXPECT_FALSE(snap->selection.density.empty());
  EXPECT_EQ(snap->generation, runner->generation());
}

TEST_F(RunnerTest, DraggingASliderRerunsOnceAfterTheDebounceFromThatStage) {
  runOnce();
  gui::ParamModel model(params, "trunks");
  gui::ParamPanel panel(&model, gui::paramGroupsOf(pipelineById("trunks")));
  QObject::connect(&model, &gui::ParamModel::changed, runner.get(),
                   [&](const QString&) { runner->requestRun(model.params()); });
  runner->setDebounceMs(80);
  QSignalSpy finished(runner.get(), &TrunkRunner::finished);

  for (const char* key : {"t_o", "hole_angle"}) {  // stage 6, then stage 4
    SCOPED_TRACE(key);
    finished.clear();
    const int runsBefore = runner->runCount();
    QSlider* slider = panel.sliderFor(key);
    ASSERT_NE(slider, nullptr);
    // A drag: several moves within the debounce interval.
    for (int step = 1; step <= 5; ++step) slider->setValue(slider->value() + 1);
    EXPECT_EQ(runner->runCount(), runsBefore) << "ran before the debounce elapsed";
    ASSERT_TRUE(finished.wait(kTimeoutMs));
    settle(*runner);
    EXPECT_EQ(runner->runCount(), runsBefore + 1);
    EXPECT_EQ(finished.count(), 1);
    EXPECT_EQ(runner->lastFirstRecomputed(), trunks::trunkPipeline().stageOf(key));
    const auto snap = finished.at(0).at(0).value<TrunkSnapshotPtr>();
    EXPECT_DOUBLE_EQ(snap->params.value(key), model.value(key));
  }
}

TEST_F(RunnerTest, ANewerRequestDiscardsTheRunningOnesResult) {
  runOnce();
  ParamSet older = params, newer = params;
  older.set("mu_n", 0.04);
  newer.set("mu_n", 0.06);
  QSignalSpy finished(runner.get(), &TrunkRunner::finished);
  const int runs = runner->runCount(), discarded = runner->discardedCount();
  runner->runNow(older);  // starts (or is cancelled before it starts)...
  runner->runNow(newer);  // ...and is superseded before its result can arrive
  ASSERT_TRUE(finished.wait(kTimeoutMs));
  settle(*runner);
  EXPECT_EQ(runner->runCount(), runs + 2);
  EXPECT_EQ(finished.count(), 1);
  EXPECT_EQ(runner->discardedCount(), discarded + 1);
  const auto snap = finished.at(0).at(0).value<TrunkSnapshotPtr>();
  EXPECT_DOUBLE_EQ(snap->params.value("mu_n"), 0.06);
  EXPECT_EQ(snap->generation, runner->generation());
  // The snapshot is at the newer geometry, not a mix with the older run.
  EXPECT_DOUBLE_EQ(snap->polar.back().geometry.mu, 0.06);

  // An older run that completes on the worker before the newer request: its
  // result is already queued for the GUI thread, and must still be dropped.
  finished.clear();
  const int completed = runner->workerRunsCompleted(), discarded2 = runner->discardedCount();
  runner->runNow(older);
  // Sleep without an event loop, so the older result cannot be delivered yet.
  for (int i = 0; i < kTimeoutMs / 5 && runner->workerRunsCompleted() == completed; ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  ASSERT_EQ(runner->workerRunsCompleted(), completed + 1);
  runner->runNow(newer);
  ASSERT_TRUE(finished.wait(kTimeoutMs));
  settle(*runner);
  EXPECT_EQ(finished.count(), 1);
  EXPECT_EQ(runner->discardedCount(), discarded2 + 1);
  EXPECT_DOUBLE_EQ(finished.at(0).at(0).value<TrunkSnapshotPtr>()->params.value("mu_n"), 0.06);

  // Debounced requests in quick succession: one run, with the newer values.
  finished.clear();
  const int runs2 = runner->runCount();
  runner->setDebounceMs(50);
  runner->requestRun(older);
  runner->requestRun(params);
  ASSERT_TRUE(finished.wait(kTimeoutMs));
  settle(*runner);
  EXPECT_EQ(runner->runCount(), runs2 + 1);
  EXPECT_EQ(finished.count(), 1);
  EXPECT_DOUBLE_EQ(finished.at(0).at(0).value<TrunkSnapshotPtr>()->params.value("mu_n"), 0.05);
}

TEST_F(RunnerTest, SnapshotsStayUnchangedByLaterRuns) {
  runOnce();
  const TrunkSnapshotPtr first = runner->lastSnapshot();
  ASSERT_TRUE(first);
  const cv::Mat occupiedCopy = first->polar.back().occupied.clone();
  const auto detections = first->selection.detections.size();
  ParamSet other = params;
  other.set("lateral_fill", 1.0);  // re-runs polar images on the worker's own frame
  QSignalSpy finished(runner.get(), &TrunkRunner::finished);
  runner->runNow(other);
  ASSERT_TRUE(finished.wait(kTimeoutMs));
  EXPECT_EQ(runner->lastFirstRecomputed(), trunks::trunkPipeline().stageOf("lateral_fill"));
  EXPECT_EQ(cv::countNonZero(occupiedCopy != first->polar.back().occupied), 0);
  EXPECT_EQ(first->selection.detections.size(), detections);
  EXPECT_NE(runner->lastSnapshot(), first);
}

TEST_F(RunnerTest, AFailingStageIsReportedNotCrashed) {
  runner->setFrame(std::make_shared<const PointCloud>());
  QSignalSpy failed(runner.get(), &TrunkRunner::failed);
  QSignalSpy finished(runner.get(), &TrunkRunner::finished);
  runner->runNow(params);
  ASSERT_TRUE(failed.wait(kTimeoutMs));
  EXPECT_TRUE(failed.at(0).at(0).toString().contains("no points"));
  EXPECT_EQ(finished.count(), 0);
}
