// The detection tables say what each row is once the frame is scored
// (matched, false positive, missed truth, rejected), agree with the core's
// evaluation of the same detections, and filter down to the errors.
#include <gtest/gtest.h>

#include "widgets/test_app.h"

#include <QSignalSpy>
#include <QTableWidget>
#include <map>

#include "apples/apple_eval.h"
#include "apples/apple_workbench.h"
#include "common/annotation_document.h"
#include "common/detection_status.h"
#include "trunks/annotation_tool.h"
#include "trunks/detection_table.h"
#include "trunks/rejection.h"
#include "trunks/trunk_batch.h"
#include "trunks/trunk_eval.h"
#include "trunks/trunk_workbench.h"

using namespace orchard;
using namespace orchard::gui;
using orchard::gui::testing::ensureApp;

namespace {

std::map<DetectionStatus, int> statusCounts(const QTableWidget& table, int column) {
  std::map<DetectionStatus, int> n;
  for (int row = 0; row < table.rowCount(); ++row) {
    const auto s = statusOf(table, row, column);
    EXPECT_TRUE(s) << "row " << row << " has no status";
    if (s) ++n[*s];
  }
  return n;
}

}  // namespace

TEST(DetectionStatus, TheTrunkTableMarksMatchesFalsePositivesAndMissesAsTheEvaluationDoes) {
  ensureApp();
  TrunkWorkbench wb;
  QSignalSpy done(&wb.runner(), &TrunkRunner::finished);
  wb.setFrame(wb.demoFrame());
  ASSERT_TRUE(done.wait(60000));
  DetectionTable* table = wb.table();
  const auto& dets = wb.lastSnapshot()->selection.detections;
  const TrunkEvaluation before = evaluateTrunks(trunks::acceptedTrunks(dets), wb.annotations()->truth());
  ASSERT_GE(before.matches.size(), 2u);
  // Move a found trunk 3 m sideways (an annotation edit: the table is
  // re-scored without a re-run): its detection becomes a false positive,
  // the moved truth a miss.
  const int movedTruth = before.matches[0].truth;
  const TrunkTruth original = wb.annotations()->truth().trunks[static_cast<std::size_t>(movedTruth)];
  ASSERT_TRUE(wb.annotations()->moveTrunk(movedTruth, original.x, original.y + 3));
  const TrunkEvaluation e = evaluateTrunks(trunks::acceptedTrunks(dets), wb.annotations()->truth());
  ASSERT_EQ(e.falsePositives.size(), before.falsePositives.size() + 1);
  ASSERT_EQ(e.missed.size(), before.missed.size() + 1);
  int rejected = 0;
  for (const auto& d : dets) rejected += !d.accepted;
  auto n = statusCounts(*table, DetectionTable::kStatusColumn);
  EXPECT_EQ(n[DetectionStatus::Matched], static_cast<int>(e.matches.size()));
  EXPECT_EQ(n[DetectionStatus::FalsePositive], static_cast<int>(e.falsePositives.size()));
  EXPECT_EQ(n[DetectionStatus::DontCare], static_cast<int>(e.ignoredMatches.size()));
  EXPECT_EQ(n[DetectionStatus::MissedTruth], static_cast<int>(e.missed.size()));
  EXPECT_EQ(n[DetectionStatus::Rejected], rejected);
  EXPECT_EQ(n[DetectionStatus::Accepted], 0) << "a scored frame leaves no accepted row unscored";
  EXPECT_EQ(table->rowCount(), static_cast<int>(dets.size() + e.missed.size()));
  // A rejected row names the tests it failed; an accepted one is blank there.
  ASSERT_GE(rejected, 1) << "the demo frame has a rejected candidate";
  for (std::size_t i = 0; i < dets.size(); ++i) {
    const QTableWidgetItem* why = table->item(static_cast<int>(i), DetectionTable::kRejectedByColumn);
    ASSERT_NE(why, nullptr);
    EXPECT_EQ(why->text().isEmpty(), dets[i].accepted) << "row " << i << ": " << why->text().toStdString();
    EXPECT_EQ(why->text().toStdString().substr(0, trunks::rejectionText(dets[i].rejectedBy).size()),
              trunks::rejectionText(dets[i].rejectedBy));
  }
  // The rows below the detections are the misses, with the truth's place.
  const int missedRow = static_cast<int>(dets.size());
  const auto missedAt = [&](int row) { return table->item(row, 1)->data(Qt::UserRole).toInt(); };
  int movedRow = -1;
  for (int row = missedRow; row < table->rowCount(); ++row)
    if (missedAt(row) == movedTruth) movedRow = row;
  ASSERT_GE(movedRow, missedRow) << "the moved trunk is listed as missed";
  EXPECT_EQ(table->item(movedRow, 3)->text(), QString::number(original.x, 'f', 2));
  EXPECT_EQ(table->item(movedRow, 4)->text(), QString::number(original.y + 3, 'f', 2));

  // The filter lists only the errors, with the counts in its entries.
  StatusFilter* filter = table->filter();
  filter->setShow(StatusFilter::Errors);
  EXPECT_EQ(filter->shownRows(), static_cast<int>(e.falsePositives.size() + e.missed.size()));
  for (int row = 0; row < table->rowCount(); ++row)
    if (!table->isRowHidden(row)) {
      const DetectionStatus s = *statusOf(*table, row, DetectionTable::kStatusColumn);
      EXPECT_TRUE(s == DetectionStatus::FalsePositive || s == DetectionStatus::MissedTruth);
    }
  EXPECT_TRUE(filter->currentText().endsWith(QStringLiteral("(%1)").arg(filter->shownRows())))
      << filter->currentText().toStdString();
  filter->setShow(StatusFilter::RejectedOnly);
  EXPECT_EQ(filter->shownRows(), rejected);
  filter->setShow(StatusFilter::All);
  EXPECT_EQ(filter->shownRows(), table->rowCount());

  // A missed row selects its truth; a detection row its detection.
  QSignalSpy truthPicked(table, &DetectionTable::truthSelected);
  table->selectRow(movedRow);
  ASSERT_EQ(truthPicked.count(), 1);
  EXPECT_EQ(truthPicked.first().at(0).toInt(), movedTruth);
  EXPECT_EQ(wb.annotationTool()->selectedTruth(), movedTruth);
  EXPECT_EQ(table->highlightedDetection(), -1);
  table->selectRow(0);
  EXPECT_EQ(table->highlightedDetection(), 0);

  // Undo puts the trunk back: the table is as before the edit.
  wb.undoStack()->undo();
  n = statusCounts(*table, DetectionTable::kStatusColumn);
  EXPECT_EQ(n[DetectionStatus::MissedTruth], static_cast<int>(before.missed.size()));
  EXPECT_EQ(n[DetectionStatus::FalsePositive], static_cast<int>(before.falsePositives.size()));
  EXPECT_EQ(n[DetectionStatus::Matched], static_cast<int>(before.matches.size()));
}
TEST(DetectionStatus, WithoutGroundTruthRowsAreOnlyAcceptedOrRejected) {
  ensureApp();
  TrunkWorkbench wb;
  LoadedFrame f = wb.demoFrame();
  f.truth.reset();
  QSignalSpy done(&wb.runner(), &TrunkRunner::finished);
  wb.setFrame(f);
  ASSERT_TRUE(done.wait(60000));
  auto n = statusCounts(*wb.table(), DetectionTable::kStatusColumn);
  int accepted = 0;
  for (const auto& d : wb.lastSnapshot()->selection.detections) accepted += d.accepted;
  EXPECT_EQ(n[DetectionStatus::Accepted], accepted);
  EXPECT_EQ(n[DetectionStatus::Matched] + n[DetectionStatus::FalsePositive] + n[DetectionStatus::MissedTruth], 0);
}

TEST(DetectionStatus, TheAppleTableMarksMatchesFalsePositivesAndMisses) {
  ensureApp();
  AppleWorkbench wb;
  LoadedFrame f = wb.demoFrame();
  ASSERT_TRUE(f.truth && f.truth->apples.size() >= 2);
  FrameTruth truth = *f.truth;
  truth.apples[0].centre.x() += 0.5;  // half a metre off: a false positive and a miss
  f.truth = truth;
  QSignalSpy done(&wb, &PipelineWorkbench::runFinished);
  wb.setFrame(f);
  ASSERT_TRUE(done.wait(60000));
  std::vector<apples::DetectedApple> detected;
  for (const auto& a : wb.lastSnapshot()->apples) detected.push_back({a.centre, a.diameter, a.u, a.v});
  const apples::AppleEvaluation e = apples::evaluateApples(detected, wb.annotations()->truth().apples);
  ASSERT_GE(e.missed.size(), 1u);
  auto n = statusCounts(*wb.table(), AppleWorkbench::kStatusColumn);
  EXPECT_EQ(n[DetectionStatus::FalsePositive], static_cast<int>(e.falsePositiveIndices.size()));
  EXPECT_EQ(n[DetectionStatus::MissedTruth], static_cast<int>(e.missed.size()));
  EXPECT_EQ(n[DetectionStatus::Matched] + n[DetectionStatus::DontCare], static_cast<int>(e.matches.size()));
  EXPECT_EQ(wb.table()->rowCount(), static_cast<int>(detected.size() + e.missed.size()));
  wb.statusFilter()->setShow(StatusFilter::Missed);
  EXPECT_EQ(wb.statusFilter()->shownRows(), static_cast<int>(e.missed.size()));
  // A missed row selects its truth apple.
  wb.table()->selectRow(static_cast<int>(detected.size()));
  EXPECT_EQ(wb.selectedApple(), e.missed[0]);
}
