// The metrics panel: its values follow a parameter change (compared with the
// previous set), annotation edits leave that baseline alone, and each error
// of the frame jumps to its object.
#include <gtest/gtest.h>

#include "widgets/test_app.h"
#include "widgets/test_scenes.h"

#include <QListWidget>
#include <QSignalSpy>
#include <QTest>

#include "trunks/dataset_scorer.h"
#include "framework/cloud.h"
#include "trunks/metrics_panel.h"
#include "synth/orchard_scene.h"
#include "trunks/trunk_pipeline.h"

using namespace orchard;
using orchard::gui::DatasetScore;
using orchard::gui::DatasetScorer;
using orchard::gui::MetricsPanel;
using Section = MetricsPanel::Section;
using Column = MetricsPanel::Column;
using Trend = MetricsPanel::Trend;

namespace {

using orchard::gui::testing::ensureApp;

constexpr int kTimeoutMs = 120000;

const std::vector<trunks::TrunkBatchInput>& dataset() { return orchard::gui::testing::smallDataset(); }

int totalRow(const MetricsPanel& p, Section s) { return p.bandCount(s) - 1; }

// A frame with three truths at 2, 7 and 12 m.
FrameTruth threeTrunks() {
  FrameTruth t;
  t.trunks = {{2.0, 0.0, 0.3, true}, {7.0, 1.0, 0.3, true}, {12.0, -1.0, 0.3, true}};
  return t;
}

}  // namespace

TEST(MetricsPanel, ValuesChangeWhenAParameterChanges) {
  ensureApp();
  DatasetScorer scorer;
  MetricsPanel panel;
  scorer.setInputs(dataset());
  QObject::connect(&scorer, &DatasetScorer::scored, &panel, [&](const DatasetScore& s) {
    panel.setDatasetEvaluation(s.total, s.annotatedFrames, static_cast<int>(s.perFrame.size()));
    panel.setFrameEvaluation(s.perFrame[0]);
  });
  QSignalSpy scored(&scorer, &DatasetScorer::scored);
  ParamSet params = trunks::trunkPipeline().defaultParams();
  params.set("t_o", 200);
  scorer.scoreNow(params);
  ASSERT_TRUE(scored.wait(kTimeoutMs));
  const int row = totalRow(panel, Section::Dataset);
  EXPECT_EQ(panel.bandName(Section::Dataset, row), "Total");
  EXPECT_EQ(panel.bandCount(Section::Dataset), 4);
  const QString recallBefore = panel.cellText(Section::Dataset, row, Column::Recall);
  EXPECT_EQ(panel.trend(Section::Dataset, row, Column::Recall), Trend::None) << "no previous set yet";
  EXPECT_FALSE(recallBefore.contains("▼"));
  EXPECT_TRUE(panel.summaryText(Section::Dataset).contains("2 of 2"))
      << panel.summaryText(Section::Dataset).toStdString();
  const double recall200 = scored.last().at(0).value<DatasetScore>().total->bands.back().recall();

  panel.parametersChanged();
  params.set("t_o", 3000);
  scorer.scoreNow(params);
  ASSERT_TRUE(scored.wait(kTimeoutMs));
  const double recall3000 = scored.last().at(0).value<DatasetScore>().total->bands.back().recall();
  ASSERT_LT(recall3000, recall200) << "a far higher T_O must reject trunks";
  const QString recallAfter = panel.cellText(Section::Dataset, row, Column::Recall);
  EXPECT_NE(recallAfter, recallBefore);
  EXPECT_EQ(panel.trend(Section::Dataset, row, Column::Recall), Trend::Worse);
  EXPECT_TRUE(recallAfter.contains("▼")) << recallAfter.toStdString();
  // The previous value is shown next to the new one.
  EXPECT_TRUE(recallAfter.contains(QString::number(100 * recall200, 'f', 1))) << recallAfter.toStdString();
  // The current frame's section moved the same way.
  EXPECT_NE(panel.trend(Section::Frame, totalRow(panel, Section::Frame), Column::Recall), Trend::None);

  // Back to 200: better than 3000.
  panel.parametersChanged();
  params.set("t_o", 200);
  scorer.scoreNow(params);
  ASSERT_TRUE(scored.wait(kTimeoutMs));
  EXPECT_EQ(panel.trend(Section::Dataset, row, Column::Recall), Trend::Better);
  EXPECT_TRUE(panel.cellText(Section::Dataset, row, Column::Recall).contains("▲"));
}

TEST(MetricsPanel, AnnotationEditsDoNotMoveTheBaseline) {
  ensureApp();
  MetricsPanel panel;
  const FrameTruth truth = threeTrunks();
  // Parameter set A finds all three trunks, set B only the nearest one.
  const std::vector<DetectedTrunk> a{{2.05, 0.0}, {7.0, 1.1}, {12.0, -1.0}}, b{{2.05, 0.0}};
  panel.setFrameEvaluation(evaluateTrunks(a, truth));
  const int row = totalRow(panel, Section::Frame);
  EXPECT_TRUE(panel.cellText(Section::Frame, row, Column::Recall).startsWith("100.0 %"));
  panel.parametersChanged();
  panel.setFrameEvaluation(evaluateTrunks(b, truth));
  EXPECT_EQ(panel.trend(Section::Frame, row, Column::Recall), Trend::Worse);
  EXPECT_TRUE(panel.cellText(Section::Frame, row, Column::Recall).contains("(100.0 %)"));
  EXPECT_EQ(panel.trend(Section::Frame, row, Column::Precision), Trend::Same);
  EXPECT_TRUE(panel.cellText(Section::Frame, row, Column::Precision).contains("="));

  // The annotator removes the two trunks B misses: B now has full recall,
  // compared with A's values still (no parametersChanged in between).
  FrameTruth edited = truth;
  edited.trunks.resize(1);
  panel.setFrameEvaluation(evaluateTrunks(b, edited));
  EXPECT_EQ(panel.trend(Section::Frame, row, Column::Recall), Trend::Same);
  EXPECT_TRUE(panel.cellText(Section::Frame, row, Column::Recall).contains("(100.0 %)"));
  panel.setFrameEvaluation(evaluateTrunks(b, truth));  // edit undone
  EXPECT_EQ(panel.trend(Section::Frame, row, Column::Recall), Trend::Worse);

  // A parameter change makes the shown values the new baseline.
  panel.parametersChanged();
  panel.setFrameEvaluation(evaluateTrunks(a, truth));
  EXPECT_EQ(panel.trend(Section::Frame, row, Column::Recall), Trend::Better);
  EXPECT_TRUE(panel.cellText(Section::Frame, row, Column::Recall).contains("(33.3 %)"));
  // Position error: lower is better; per band as well as in total.
  EXPECT_NE(panel.cellText(Section::Frame, row, Column::PositionError).indexOf(" m"), -1);
  EXPECT_NE(panel.cellText(Section::Frame, 0, Column::PositionError).indexOf(" m"), -1)
      << panel.cellText(Section::Frame, 0, Column::PositionError).toStdString();
  // Another frame: no baseline.
  panel.resetFrameBaseline();
  EXPECT_EQ(panel.trend(Section::Frame, row, Column::Recall), Trend::None);
  // No ground truth: placeholders, not stale values.
  panel.setFrameEvaluation(std::nullopt);
  EXPECT_EQ(panel.cellText(Section::Frame, row, Column::Recall), "–");
  EXPECT_EQ(panel.bandCount(Section::Frame), 4);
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
  panel.setFrameEvaluation(e);
  panel.setFrameErrors(e, det, truth);
  ASSERT_EQ(panel.errorCount(), 3);
  EXPECT_EQ(panel.errorText(0), "missed trunk at x=7.00, y=1.00, 7.1 m");
  EXPECT_TRUE(panel.errorText(1).startsWith("missed trunk at x=12.00, y=-1.00"));
  EXPECT_EQ(panel.errorText(2), "false positive at x=4.00, y=3.00, 5.0 m");

  QSignalSpy jump(&panel, &MetricsPanel::jumpTo);
  QListWidget* list = panel.errorList();
  ASSERT_TRUE(QTest::qWaitForWindowExposed(&panel));
  for (int row : {2, 1}) {
    const QRect r = list->visualItemRect(list->item(row));
    QTest::mouseClick(list->viewport(), Qt::LeftButton, {}, r.center());
  }
  ASSERT_EQ(jump.count(), 2);
  EXPECT_DOUBLE_EQ(jump.at(0).at(0).toDouble(), 4.0);
  EXPECT_DOUBLE_EQ(jump.at(0).at(1).toDouble(), 3.0);
  EXPECT_FALSE(jump.at(0).at(2).toBool());
  EXPECT_EQ(jump.at(0).at(3).toInt(), 0);  // index into the detections
  EXPECT_DOUBLE_EQ(jump.at(1).at(0).toDouble(), 12.0);
  EXPECT_DOUBLE_EQ(jump.at(1).at(1).toDouble(), -1.0);
  EXPECT_TRUE(jump.at(1).at(2).toBool());
  EXPECT_EQ(jump.at(1).at(3).toInt(), 2);  // index into the truth's trunks

  // Indices that do not fit the lists given are skipped, never a crash.
  TrunkEvaluation bad = e;
  bad.missed.push_back(99);
  bad.falsePositives.push_back(-1);
  panel.setFrameErrors(bad, det, truth);
  EXPECT_EQ(panel.errorCount(), 3);
  panel.setFrameEvaluation(std::nullopt);
  EXPECT_EQ(panel.errorCount(), 0);
}
