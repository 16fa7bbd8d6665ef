// The metrics panel: its values follow a parameter change (compared with the
// previous set), annotation edits leave that baseline alone, and each error
// of the frame jumps to its object.
#include <gtest/gtest.h>

#include "widgets/test_app.h"
#include "widgets/test_scenes.h"

#include <QListWidget>
#include <QSignalSpy>
#include <QTest>

#include "common/dataset_scorer.h"
#include "framework/cloud.h"
#include "common/metrics_panel.h"
#include "synth/orchard_scene.h"
#include "registry/pipelines.h"
#include "trunks/trunk_interface.h"
#include "trunks/trunk_pipeline.h"
#include "trunks/trunk_workbench.h"

using namespace orchard;
using orchard::gui::DatasetScore;
using orchard::gui::DatasetScorer;
using orchard::gui::MetricsPanel;
using Section = MetricsPanel::Section;
using ErrorItem = MetricsPanel::ErrorItem;
using Trend = MetricsPanel::Trend;

namespace {

using orchard::gui::testing::ensureApp;

constexpr int kTimeoutMs = 120000;

const std::vector<trunks::TrunkBatchInput>& dataset() { return orchard::gui::testing::smallDataset(); }

int totalRow(const MetricsPanel& p, Section s) { return p.rowCount(s) - 1; }

// The panel shows the figures the trunk pipeline's interface gives.
const PipelineInterface& trunkInterface() { return pipelineById("trunks"); }
MetricList metricsOf(const TrunkEvaluation& e) { return trunkInterface().metrics(Evaluation(e)); }
std::optional<MetricList> metricsOf(const std::optional<Evaluation>& e) {
  return e ? std::optional(trunkInterface().metrics(*e)) : std::nullopt;
}
const TrunkEvaluation& ev(const std::optional<Evaluation>& e) { return std::any_cast<const TrunkEvaluation&>(*e); }
const QString kRecall = "recall", kPrecision = "precision", kPositionError = "error_mean";

// A frame with three truths at 2, 7 and 12 m.
FrameTruth threeTrunks() {
  FrameTruth t;
  t.trunks = {{2.0, 0.0, 0.3, true}, {7.0, 1.0, 0.3, true}, {12.0, -1.0, 0.3, true}};
  return t;
}

}  // namespace

TEST(MetricsPanel, ValuesChangeWhenAParameterChanges) {
  ensureApp();
  DatasetScorer scorer(trunkInterface());
  MetricsPanel panel;
  scorer.setInputs(trunks::trunkFrameSet(dataset()));
  QObject::connect(&scorer, &DatasetScorer::scored, &panel, [&](const DatasetScore& s) {
    panel.setDatasetMetrics(metricsOf(s.total), s.annotatedFrames, static_cast<int>(s.perFrame.size()));
    panel.setFrameMetrics(metricsOf(s.perFrame[0]));
  });
  QSignalSpy scored(&scorer, &DatasetScorer::scored);
  ParamSet params = trunks::trunkPipeline().defaultParams();
  params.set("t_o", 200);
  scorer.scoreNow(params);
  ASSERT_TRUE(scored.wait(kTimeoutMs));
  const int row = totalRow(panel, Section::Dataset);
  EXPECT_EQ(panel.rowName(Section::Dataset, row), "Total");
  EXPECT_EQ(panel.rowCount(Section::Dataset), 4);
  const QString recallBefore = panel.cellText(Section::Dataset, row, kRecall);
  EXPECT_EQ(panel.trend(Section::Dataset, row, kRecall), Trend::None) << "no previous set yet";
  EXPECT_FALSE(recallBefore.contains("▼"));
  EXPECT_TRUE(panel.summaryText(Section::Dataset).contains("2 of 2"))
      << panel.summaryText(Section::Dataset).toStdString();
  const double recall200 = ev(scored.last().at(0).value<DatasetScore>().total).bands.back().recall();

  panel.parametersChanged();
  params.set("t_o", 3000);
  scorer.scoreNow(params);
  ASSERT_TRUE(scored.wait(kTimeoutMs));
  const double recall3000 = ev(scored.last().at(0).value<DatasetScore>().total).bands.back().recall();
  ASSERT_LT(recall3000, recall200) << "a far higher T_O must reject trunks";
  const QString recallAfter = panel.cellText(Section::Dataset, row, kRecall);
  EXPECT_NE(recallAfter, recallBefore);
  EXPECT_EQ(panel.trend(Section::Dataset, row, kRecall), Trend::Worse);
  EXPECT_TRUE(recallAfter.contains("▼")) << recallAfter.toStdString();
  // The previous value is shown next to the new one.
  EXPECT_TRUE(recallAfter.contains(QString::number(100 * recall200, 'f', 1))) << recallAfter.toStdString();
  // The current frame's section moved the same way.
  EXPECT_NE(panel.trend(Section::Frame, totalRow(panel, Section::Frame), kRecall), Trend::None);

  // Back to 200: better than 3000.
  panel.parametersChanged();
  params.set("t_o", 200);
  scorer.scoreNow(params);
  ASSERT_TRUE(scored.wait(kTimeoutMs));
  EXPECT_EQ(panel.trend(Section::Dataset, row, kRecall), Trend::Better);
  EXPECT_TRUE(panel.cellText(Section::Dataset, row, kRecall).contains("▲"));
}

TEST(MetricsPanel, AnnotationEditsDoNotMoveTheBaseline) {
  ensureApp();
  MetricsPanel panel;
  const FrameTruth truth = threeTrunks();
  // Parameter set A finds all three trunks, set B only the nearest one.
  const std::vector<DetectedTrunk> a{{2.05, 0.0}, {7.0, 1.1}, {12.0, -1.0}}, b{{2.05, 0.0}};
  panel.setFrameMetrics(metricsOf(evaluateTrunks(a, truth)));
  const int row = totalRow(panel, Section::Frame);
  EXPECT_TRUE(panel.cellText(Section::Frame, row, kRecall).startsWith("100.0 %"));
  panel.parametersChanged();
  panel.setFrameMetrics(metricsOf(evaluateTrunks(b, truth)));
  EXPECT_EQ(panel.trend(Section::Frame, row, kRecall), Trend::Worse);
  EXPECT_TRUE(panel.cellText(Section::Frame, row, kRecall).contains("(100.0 %)"));
  EXPECT_EQ(panel.trend(Section::Frame, row, kPrecision), Trend::Same);
  EXPECT_TRUE(panel.cellText(Section::Frame, row, kPrecision).contains("="));

  // The annotator removes the two trunks B misses: B now has full recall,
  // compared with A's values still (no parametersChanged in between).
  FrameTruth edited = truth;
  edited.trunks.resize(1);
  panel.setFrameMetrics(metricsOf(evaluateTrunks(b, edited)));
  EXPECT_EQ(panel.trend(Section::Frame, row, kRecall), Trend::Same);
  EXPECT_TRUE(panel.cellText(Section::Frame, row, kRecall).contains("(100.0 %)"));
  panel.setFrameMetrics(metricsOf(evaluateTrunks(b, truth)));  // edit undone
  EXPECT_EQ(panel.trend(Section::Frame, row, kRecall), Trend::Worse);

  // A parameter change makes the shown values the new baseline.
  panel.parametersChanged();
  panel.setFrameMetrics(metricsOf(evaluateTrunks(a, truth)));
  EXPECT_EQ(panel.trend(Section::Frame, row, kRecall), Trend::Better);
  EXPECT_TRUE(panel.cellText(Section::Frame, row, kRecall).contains("(33.3 %)"));
  // Position error: lower is better; per band as well as in total.
  EXPECT_NE(panel.cellText(Section::Frame, row, kPositionError).indexOf(" m"), -1);
  EXPECT_NE(panel.cellText(Section::Frame, 0, kPositionError).indexOf(" m"), -1)
      << panel.cellText(Section::Frame, 0, kPositionError).toStdString();
  // Another frame: no baseline.
  panel.resetFrameBaseline();
  EXPECT_EQ(panel.trend(Section::Frame, row, kRecall), Trend::None);
  // No ground truth: placeholders, not stale values.
  panel.setFrameMetrics(std::nullopt);
  EXPECT_EQ(panel.cellText(Section::Frame, row, kRecall), "–");
  EXPECT_EQ(panel.rowCount(Section::Frame), 4);
}

TEST(MetricsPanel, ClickingAnErrorJumpsToIt) {
  ensureApp();
  MetricsPanel panel;
  panel.resize(700, 700);
  panel.show();
  const FrameTruth truth = threeTrunks();
  // Finds the 2 m trunk, misses 7 m and 12 m, and reports a false one at (4, 3).
  const std::vector<DetectedTrunk> det{{4.0, 3.0}, {2.1, 0.0}};
  const TrunkEvaluation e = evaluateTrunks(det, truth);
  panel.setFrameMetrics(metricsOf(e));
  panel.setFrameErrors(orchard::gui::trunkErrorItems(e, det, truth));
  ASSERT_EQ(panel.errorCount(), 3);
  EXPECT_EQ(panel.errorText(0), "missed trunk at x=7.00, y=1.00, 7.1 m");
  EXPECT_TRUE(panel.errorText(1).startsWith("missed trunk at x=12.00, y=-1.00"));
  EXPECT_EQ(panel.errorText(2), "false positive at x=4.00, y=3.00, 5.0 m");

  std::vector<ErrorItem> jump;
  QObject::connect(&panel, &MetricsPanel::jumpTo, &panel, [&jump](const ErrorItem& e) { jump.push_back(e); });
  QListWidget* list = panel.errorList();
  ASSERT_TRUE(QTest::qWaitForWindowExposed(&panel));
  for (int row : {2, 1}) {
    const QRect r = list->visualItemRect(list->item(row));
    QTest::mouseClick(list->viewport(), Qt::LeftButton, {}, r.center());
  }
  ASSERT_EQ(jump.size(), 2u);
  EXPECT_DOUBLE_EQ(jump[0].x, 4.0);
  EXPECT_DOUBLE_EQ(jump[0].y, 3.0);
  EXPECT_FALSE(jump[0].missed);
  EXPECT_EQ(jump[0].index, 0);  // index into the detections
  EXPECT_DOUBLE_EQ(jump[1].x, 12.0);
  EXPECT_DOUBLE_EQ(jump[1].y, -1.0);
  EXPECT_TRUE(jump[1].missed);
  EXPECT_EQ(jump[1].index, 2);  // index into the truth's trunks

  // Indices that do not fit the lists given are skipped, never a crash.
  TrunkEvaluation bad = e;
  bad.missed.push_back(99);
  bad.falsePositives.push_back(-1);
  panel.setFrameErrors(orchard::gui::trunkErrorItems(bad, det, truth));
  EXPECT_EQ(panel.errorCount(), 3);
  panel.setFrameMetrics(std::nullopt);
  EXPECT_EQ(panel.errorCount(), 0);
}
