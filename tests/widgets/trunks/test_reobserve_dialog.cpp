// "View it as a sensor": a cloud in a map frame opens with a bar that says it
// is not one sensor's view; the dialog's map places and aims the sensor by
// mouse; the re-observed view is written with the scan's tree map carried
// into its ground frame, joins the frame list and opens as one sensor's view.
#include <gtest/gtest.h>

#include "widgets/test_app.h"

#include <QSignalSpy>
#include <QTest>
#include <cstdlib>
#include <filesystem>

#include "annotation/frame_truth.h"
#include "common/annotation_document.h"
#include "common/frame_list.h"
#include "io/cloud_io.h"
#include "synth/orchard_scene.h"
#include "synth/sensor_presets.h"
#include "synth/stem_plot.h"
#include "test_temp.h"
#include "trunks/pose_map_view.h"
#include "trunks/reobserve_dialog.h"
#include "trunks/trunk_workbench.h"
#include "window/main_window.h"

using namespace orchard;
using namespace orchard::gui;
using orchard::gui::testing::ensureApp;
namespace fs = std::filesystem;

namespace {

constexpr double kOffsetX = 3, kOffsetY = 4, kGround = 49;  // the map frame of the scan

// One ideal view of a flat orchard moved into map coordinates (the ground at
// 49 m, as the TreeLS plot), with its trees as the scan's tree map.
struct MapScan {
  std::string cloud;
  FrameTruth treeMap;
};

MapScan writeMapScan(const fs::path& dir) {
  OrchardSceneOptions o;
  o.seed = 23;
  o.slopeDeg = 0;
  o.camera.width = 640;
  o.camera.height = 360;
  o.camera = withoutArtefacts(o.camera);
  const SyntheticFrame f = renderOrchard(o);
  PointCloud map;
  for (const auto& p : f.cloud.points)
    if (p.allFinite())
      map.points.push_back((f.sensorToGround * p.cast<double>() + Eigen::Vector3d(kOffsetX, kOffsetY, kGround)).cast<float>());
  map.setUnorganized();
  MapScan s;
  s.cloud = (dir / "plot_map.pcd").string();
  saveCloud(map, s.cloud);
  s.treeMap = f.truth;
  for (auto& t : s.treeMap.trunks) {
    t.x += kOffsetX;
    t.y += kOffsetY;
    t.visible = true;
  }
  saveFrameTruth(s.treeMap, sidecarPathFor(s.cloud));
  return s;
}

TrunkWorkbench* trunkBench(MainWindow& w) { return dynamic_cast<TrunkWorkbench*>(&w.activeWorkbench()); }

}  // namespace

TEST(ReobserveDialog, AMapScanIsViewedAsASensorAndTheViewJoinsTheFrameList) {
  ensureApp();
  const fs::path dir = orchard::testing::scratchDir("ReobserveDialog");
  const MapScan scan = writeMapScan(dir);
  MainWindow::Options options;
  options.files = {QString::fromStdString(scan.cloud)};
  options.restoreLayout = false;
  MainWindow w(options);
  w.resize(1600, 1000);
  w.show();
  TrunkWorkbench* wb = trunkBench(w);
  ASSERT_NE(wb, nullptr);
  QSignalSpy ran(wb, &PipelineWorkbench::runFinished);
  ASSERT_TRUE(ran.wait(60000));
  ASSERT_EQ(w.frames()->count(), 1);
  EXPECT_FALSE(wb->notSingleViewBar()->isHidden()) << "the map scan is not one sensor's view";

  ReobserveDialog* dialog = wb->openReobserveDialog();
  ASSERT_NE(dialog, nullptr);
  EXPECT_TRUE(dialog->isVisible());
  EXPECT_FALSE(dialog->isModal());
  QTest::qWait(50);
  // On the map: a click places the sensor, a drag towards +x aims it east.
  PoseMapView* map = dialog->map();
  const QPoint at = map->mapFromScene(PoseMapView::sceneAt(kOffsetX + 0.5, kOffsetY - 0.5));
  const QPoint east = map->mapFromScene(PoseMapView::sceneAt(kOffsetX + 6, kOffsetY - 0.5));
  QTest::mousePress(map->viewport(), Qt::LeftButton, {}, at);
  QTest::mouseMove(map->viewport(), east);
  QTest::mouseRelease(map->viewport(), Qt::LeftButton, {}, east);
  const double cell = std::max(map->cellSize(), 2.0 / map->transform().m11());  // a screen pixel or two
  EXPECT_NEAR(dialog->pose().x, kOffsetX + 0.5, cell);
  EXPECT_NEAR(dialog->pose().y, kOffsetY - 0.5, cell);
  EXPECT_NEAR(dialog->pose().yawDeg, 0, 1.5);
  if (const char* shots = std::getenv("ORCHARD_GUI_SHOTS"))  // for the README, as the GUI session's
    dialog->grab().save(QString::fromLocal8Bit(shots) + "/reobserve-dialog.png");

  // The scan's own camera pose, by number: the view is the scan again, and
  // the carried trees are the rendered view's truth.
  dialog->setSensor("ideal");
  dialog->setPose(kOffsetX, kOffsetY, 1.0, 0, 10);
  QSignalSpy created(dialog, &ReobserveDialog::created);
  QSignalSpy nextRun(wb, &PipelineWorkbench::runFinished);
  dialog->reobserve();
  ASSERT_TRUE(created.wait(60000));
  const QString out = created.first().at(0).toString();
  EXPECT_TRUE(QFileInfo::exists(out));
  EXPECT_EQ(QFileInfo(out).absolutePath(), QString::fromStdString(dir.string())) << "beside the scan";
  const FrameTruth carried = loadFrameTruth(sidecarPathFor(out.toStdString()));
  ASSERT_GE(carried.trunks.size(), 3u);
  for (const auto& t : carried.trunks) {
    double nearest = 1e9;
    for (const auto& m : scan.treeMap.trunks) nearest = std::min(nearest, std::hypot(m.x - kOffsetX - t.x, m.y - kOffsetY - t.y));
    EXPECT_LT(nearest, 0.001) << "each carried tree is a map tree in the view's ground frame (sidecars keep mm)";
  }
  EXPECT_NE(carried.source.find("plot_map.pcd"), std::string::npos) << carried.source;

  // The view joined the frame list, is open, and is one sensor's view.
  ASSERT_TRUE(nextRun.wait(60000));
  EXPECT_EQ(w.frames()->count(), 2);
  EXPECT_EQ(w.frames()->currentRow(), 1);
  EXPECT_TRUE(wb->notSingleViewBar()->isHidden());
  EXPECT_EQ(wb->annotations()->truth().trunks.size(), carried.trunks.size()) << "its sidecar is its ground truth";
  EXPECT_EQ(w.frames()->stateAt(1), FrameList::State::Annotated);

  // The same pose again rewrites the same frame: no duplicate row.
  QSignalSpy again(dialog, &ReobserveDialog::created);
  dialog->reobserve();
  ASSERT_TRUE(again.wait(60000));
  QTest::qWait(100);
  EXPECT_EQ(w.frames()->count(), 2);
}

// A plot scan without a sidecar: the dialog derives the tree map from the
// scan's breast-height slice, draws it, and carries it into the view.
TEST(ReobserveDialog, AScanWithoutATreeMapGetsOneDerivedFromItsStems) {
  ensureApp();
  const fs::path dir = orchard::testing::scratchDir("ReobserveDialogStems");
  StemPlotOptions o;
  o.seed = 9;
  const std::string path = (dir / "stems.pcd").string();
  saveCloud(renderStemPlot(o), path);
  ReobserveDialog dialog;
  dialog.setScan(QString::fromStdString(path), std::make_shared<const PointCloud>(loadCloud(path)), std::nullopt);
  EXPECT_FALSE(dialog.treeMap());
  QSignalSpy ready(&dialog, &ReobserveDialog::treeMapReady);
  dialog.deriveTreeMap();
  ASSERT_TRUE(ready.wait(60000));
  ASSERT_TRUE(dialog.treeMap());
  EXPECT_EQ(dialog.treeMap()->trunks.size(), o.stems.size());
  EXPECT_EQ(ready.first().at(0).toInt(), static_cast<int>(o.stems.size()));
  // From the west edge looking east, at 1.2 m: the view carries stems.
  dialog.setPose(-1, 5, 1.2, 0, 10);
  QSignalSpy created(&dialog, &ReobserveDialog::created);
  dialog.reobserve();
  ASSERT_TRUE(created.wait(60000));
  const FrameTruth carried = loadFrameTruth(sidecarPathFor(created.first().at(0).toString().toStdString()));
  EXPECT_GE(carried.trunks.size(), 2u);
  EXPECT_NE(carried.source.find("stems.pcd"), std::string::npos);
}
