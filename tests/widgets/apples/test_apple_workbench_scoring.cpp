// The apple workbench scores through the shared pipeline interface: its
// Sweep tab sweeps a parameter over the frame list and "Use best value" is
// one undoable parameter change; its Metrics tab marks the dataset's TPR
// better or worse than the previous parameter set.
#include <gtest/gtest.h>

#include "widgets/test_app.h"
#include "cli_run.h"

#include <QListWidget>
#include <QPushButton>
#include <QTabWidget>
#include <QSignalSpy>
#include <QTest>
#include <QUndoStack>
#include <filesystem>

#include "apples/apple_eval.h"
#include "apples/apple_runner.h"
#include "apples/apple_workbench.h"
#include "common/annotation_document.h"
#include "common/dataset_scorer.h"
#include "common/metrics_panel.h"
#include "common/param_model.h"
#include "common/sweep_panel.h"

using namespace orchard;
using namespace orchard::gui;
using orchard::gui::testing::ensureApp;

#ifdef ORCHARD_CLI
namespace {

constexpr int kTimeoutMs = 120000;

// Two synthetic trees on disk, with their truth sidecars, as a user's frame list.
QStringList twoTrees(const std::string& name) {
  const std::string dir = ::testing::TempDir() + "/" + name;
  std::filesystem::remove_all(dir);
  QStringList frames;
  for (int seed : {3, 4}) {
    const auto r = orchard::testing::runCli(
        ORCHARD_CLI, "synth apples --seed " + std::to_string(seed) + " --name t" + std::to_string(seed) + " --out " + dir);
    EXPECT_EQ(r.status, 0) << r.output;
    frames << QString::fromStdString(dir + "/t" + std::to_string(seed) + "_C.png");
  }
  return frames;
}

bool waitForScore(AppleWorkbench& wb, QSignalSpy& scored) {
  for (int i = 0; i < kTimeoutMs / 10 && (scored.isEmpty() || wb.scorer()->busy()); ++i) QTest::qWait(10);
  return !scored.isEmpty() && !wb.scorer()->busy();
}

int rowOf(const MetricsPanel& panel, MetricsPanel::Section section, const QString& group) {
  for (int r = 0; r < panel.rowCount(section); ++r)
    if (panel.rowName(section, r) == group) return r;
  return -1;
}

}  // namespace

TEST(AppleWorkbenchScoring, TheSweepTabSweepsTheFrameListAndItsBestValueIsOneUndoableChange) {
  ensureApp();
  AppleWorkbench wb;
  QSignalSpy scored(wb.scorer(), &DatasetScorer::scored);
  wb.setFrames(twoTrees("apple_wb_sweep"));
  ASSERT_TRUE(waitForScore(wb, scored));
  ASSERT_EQ(wb.datasetFrameCount(), 2);

  SweepPanel* sweep = wb.sweepPanel();
  ASSERT_NE(sweep, nullptr);
  EXPECT_EQ(sweep->key(), "min_cluster") << "the apple pipeline's own default sweep key";
  // From a noise threshold that keeps every apple to one that drops them all.
  sweep->setRange(100, 100000, 49950);
  QSignalSpy finished(sweep, &SweepPanel::sweepFinished);
  QTest::mouseClick(sweep->runButton(), Qt::LeftButton);
  ASSERT_TRUE(finished.wait(kTimeoutMs)) << sweep->statusText().toStdString();
  ASSERT_EQ(sweep->points().size(), 3u);
  EXPECT_TRUE(sweep->statusText().contains("2 annotated frames")) << sweep->statusText().toStdString();
  const auto tpr = [&](std::size_t i) {
    return std::any_cast<const apples::AppleEvaluation&>(sweep->points()[i].evaluation).all().tpr();
  };
  EXPECT_GT(tpr(0), 0.5);
  EXPECT_EQ(tpr(2), 0.0) << "no cluster has 100,000 points";
  EXPECT_EQ(sweep->bestIndex(), 0);
  EXPECT_TRUE(sweep->csv().startsWith("min_cluster,tpr,fpr"));

  const double before = wb.model()->value("min_cluster");
  ASSERT_NE(before, 100);
  const int steps = wb.undoStack()->count();
  QTest::mouseClick(sweep->bestButton(), Qt::LeftButton);
  EXPECT_DOUBLE_EQ(wb.model()->value("min_cluster"), 100);
  EXPECT_EQ(wb.undoStack()->count(), steps + 1) << "one undoable step";
  wb.undoStack()->undo();
  EXPECT_DOUBLE_EQ(wb.model()->value("min_cluster"), before);
  wb.undoStack()->redo();
  EXPECT_DOUBLE_EQ(wb.model()->value("min_cluster"), 100);
}

TEST(AppleWorkbenchScoring, TheMetricsTabMarksTheDatasetWorseAfterAParameterChange) {
  ensureApp();
  AppleWorkbench wb;
  QSignalSpy scored(wb.scorer(), &DatasetScorer::scored);
  wb.setFrames(twoTrees("apple_wb_metrics"));
  ASSERT_TRUE(waitForScore(wb, scored));
  MetricsPanel* m = wb.metricsPanel();
  using S = MetricsPanel::Section;
  const int all = rowOf(*m, S::Dataset, "All");
  ASSERT_GE(all, 0);
  EXPECT_TRUE(m->summaryText(S::Dataset).contains("2 of 2")) << m->summaryText(S::Dataset).toStdString();
  EXPECT_EQ(m->trend(S::Dataset, all, "tpr"), MetricsPanel::Trend::None) << "no previous parameter set yet";
  const QString before = m->cellText(S::Dataset, all, "tpr");

  scored.clear();
  ASSERT_TRUE(wb.model()->set("min_cluster", 1000000));  // nothing is big enough: no apple anywhere
  ASSERT_TRUE(waitForScore(wb, scored));
  EXPECT_EQ(m->trend(S::Dataset, all, "tpr"), MetricsPanel::Trend::Worse);
  const QString after = m->cellText(S::Dataset, all, "tpr");
  EXPECT_TRUE(after.startsWith("0.0 %") && after.contains("▼")) << after.toStdString();
  EXPECT_TRUE(after.contains("(" + before.left(before.indexOf(" %")) + " %)")) << "the previous value beside it";

  scored.clear();
  wb.undoStack()->undo();  // back to the default: better than the bad value
  ASSERT_TRUE(waitForScore(wb, scored));
  EXPECT_EQ(m->trend(S::Dataset, all, "tpr"), MetricsPanel::Trend::Better);
  EXPECT_TRUE(m->cellText(S::Dataset, all, "tpr").contains("▲"));
}
#endif

// The current frame's misses and false detections are listed; clicking a
// miss selects that apple in the image.
TEST(AppleWorkbenchScoring, TheFramesErrorsAreListedAndAClickSelectsTheMissedApple) {
  ensureApp();
  AppleWorkbench wb;
  QSignalSpy done(&wb.runner(), &AppleRunner::finished);
  wb.setFrame(wb.demoFrame());
  ASSERT_TRUE(done.wait(60000));
  QTest::qWait(10);
  MetricsPanel* m = wb.metricsPanel();
  const auto e = apples::evaluateApples(
      [&] {
        std::vector<apples::DetectedApple> d;
        for (const auto& a : wb.lastSnapshot()->apples) d.push_back({a.centre, a.diameter, a.u, a.v});
        return d;
      }(),
      wb.annotations()->truth().apples);
  ASSERT_FALSE(e.missed.empty()) << "the demo tree has green apples the colour filter drops";
  EXPECT_EQ(m->errorCount(), static_cast<int>(e.missed.size() + e.falsePositiveIndices.size()));
  EXPECT_TRUE(m->errorText(0).startsWith("missed apple")) << m->errorText(0).toStdString();
  auto* details = qobject_cast<QTabWidget*>(wb.detailView());  // the Results dock's tabs
  ASSERT_NE(details, nullptr);
  details->setCurrentWidget(m);
  details->resize(900, 600);
  details->show();
  ASSERT_TRUE(QTest::qWaitForWindowExposed(details));
  QListWidget* list = m->errorList();
  QTest::mouseClick(list->viewport(), Qt::LeftButton, {}, list->visualItemRect(list->item(0)).center());
  EXPECT_GE(wb.selectedApple(), 0);
  EXPECT_NE(std::find(e.missed.begin(), e.missed.end(), wb.selectedApple()), e.missed.end());
}
