// Selecting a detection in one view selects it in the others (offscreen: the
// 3D view is its placeholder but keeps the detections and the highlight).
#include <gtest/gtest.h>

#include "widgets/test_app.h"

#include <QApplication>
#include <QTableWidget>

#include "common/cloud_view.h"
#include "trunks/trunk_cloud.h"
#include "trunks/detection_table.h"
#include "trunks/pipeline_runner.h"
#include "trunks/polar_view.h"
#include "trunks/selection_link.h"
#include "synth/orchard_scene.h"
#include "trunks/trunk_pipeline.h"

using namespace orchard;
using namespace orchard::gui;

namespace {

using orchard::gui::testing::ensureApp;

struct Views {
  PolarView polar;
  DetectionTable table;
  CloudView cloud;
  SelectionLink link{&polar, &table, &cloud};
  TrunkSnapshotPtr snapshot;
};

std::unique_ptr<Views> makeViews() {
  ensureApp();
  auto v = std::make_unique<Views>();
  OrchardSceneOptions o;
  o.camera.width = 320;
  o.camera.height = 180;
  SyntheticFrame f = renderOrchard(o);
  trunks::TrunkFrame frame;
  frame.setCloud(std::make_shared<const PointCloud>(std::move(f.cloud)));
  const ParamSet params = trunks::trunkPipeline().defaultParams();
  trunks::trunkPipeline().run(params, frame);
  v->snapshot = TrunkFrameSnapshot::of(frame, params, 1);
  v->polar.setSnapshot(v->snapshot);
  v->table.setDetections(v->snapshot->selection.detections);
  v->cloud.setCloud(*v->snapshot->cloud, v->snapshot->groundFromInput, v->snapshot->groundIndices);
  v->cloud.setDetections(trunkMarks(v->snapshot->selection.detections));
  return v;
}

}  // namespace

TEST(SelectionLink, SelectingInAnyViewSelectsInTheOthers) {
  auto v = makeViews();
  const int n = static_cast<int>(v->snapshot->selection.detections.size());
  ASSERT_GE(n, 3) << "the scene needs a few detections";
  // Table -> polar and 3D.
  v->table.selectionModel()->select(v->table.model()->index(1, 0),
                                    QItemSelectionModel::ClearAndSelect | QItemSelectionModel::Rows);
  EXPECT_EQ(v->link.selected(), 1);
  EXPECT_EQ(v->polar.highlightedDetection(), 1);
  EXPECT_EQ(v->cloud.highlighted(), 1);
  // Polar -> table and 3D (the signal a click on a square emits).
  emit v->polar.detectionSelected(2);
  EXPECT_EQ(v->table.highlightedDetection(), 2);
  EXPECT_EQ(v->cloud.highlighted(), 2);
  // 3D -> polar and table.
  emit v->cloud.detectionPicked(0);
  EXPECT_EQ(v->polar.highlightedDetection(), 0);
  EXPECT_EQ(v->table.highlightedDetection(), 0);
  // Clearing clears everywhere.
  emit v->polar.detectionSelected(-1);
  EXPECT_EQ(v->table.highlightedDetection(), -1);
  EXPECT_EQ(v->cloud.highlighted(), -1);
}

TEST(DetectionTable, OneRowPerDetectionWithItsValues) {
  auto v = makeViews();
  const auto& dets = v->snapshot->selection.detections;
  ASSERT_EQ(v->table.rowCount(), static_cast<int>(dets.size()));
  EXPECT_EQ(v->table.item(0, 1)->text(), QString::number(dets[0].range, 'f', 2));
}
