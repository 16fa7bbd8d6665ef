// The apple pipeline in the workbench: it runs on its synthetic demo tree and
// the image view draws what the core found; parameter changes re-run it;
// annotation gestures and keys edit the document and undo/redo restore it
// exactly; the runner drops stale results; view state and exports round-trip;
// bad frames never crash.
#include <gtest/gtest.h>

#include "widgets/test_app.h"
#include "cli_run.h"

#include <QAction>
#include <QMenu>
#include <QSignalSpy>
#include <QTableWidget>
#include <QTest>
#include <QTextBrowser>
#include <QUndoStack>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "common/annotation_document.h"
#include "apples/apple_image_view.h"
#include "apples/apple_runner.h"
#include "apples/apple_workbench.h"
#include "common/detection_status.h"
#include "apples/apple_pipeline.h"
#include "common/cloud_loader.h"
#include "common/cloud_view.h"
#include "common/param_model.h"
#include "synth/apple_camera.h"
#include "common/workbench.h"

using namespace orchard;
using namespace orchard::gui;
using orchard::gui::testing::ensureApp;
namespace fs = std::filesystem;

namespace {

// Loads the demo tree and waits for its first run.
void openDemo(AppleWorkbench& wb) {
  QSignalSpy done(&wb.runner(), &AppleRunner::finished);
  wb.setFrame(wb.demoFrame());
  ASSERT_TRUE(done.wait(60000));
  QTest::qWait(10);
}

QAction* actionFor(QMenu& menu, const QKeySequence& key) {
  for (QAction* a : menu.actions())
    if (a->shortcut() == key) return a;
  return nullptr;
}

void press(QMenu& menu, const QKeySequence& key) {
  QAction* a = actionFor(menu, key);
  ASSERT_NE(a, nullptr) << key.toString().toStdString();
  a->trigger();
}

}  // namespace

TEST(AppleWorkbench, RegistryListsTheTrunkStereoChainAppleAndConvexPipelines) {
  ensureApp();
  const auto all = makeWorkbenches();
  ASSERT_EQ(all.size(), 5u);
  const std::vector<QString> order{"trunks", "stereo", "stereo-trunks", "apples", "convex"};
  for (std::size_t i = 0; i < order.size(); ++i) EXPECT_EQ(all[i]->name(), order[i]);
  const auto& apples = all[3];
  EXPECT_NE(apples->mainView(), nullptr);
  EXPECT_NE(apples->detailView(), nullptr);
  std::size_t specs = 0;
  for (const auto& g : apples->paramGroups()) specs += g.specs.size();
  EXPECT_EQ(specs, apples->model()->params().specs().size());
}

TEST(AppleWorkbench, RunsOnItsDemoTreeAndDrawsWhatTheCoreFound) {
  ensureApp();
  AppleWorkbench wb;
  QSignalSpy status(&wb, &PipelineWorkbench::runFinished);
  openDemo(wb);
  const AppleSnapshotPtr s = wb.lastSnapshot();
  ASSERT_TRUE(s);
  // The core on the same frame, without the GUI, finds the same apples.
  apples::AppleFrame frame;
  frame.setRgbd(wb.demoFrame().rgbd);
  apples::applePipeline().run(apples::applePipeline().defaultParams(), frame);
  ASSERT_GT(frame.apples.size(), 5u);
  ASSERT_EQ(s->apples.size(), frame.apples.size());
  AppleImageView* view = wb.imageView();
  EXPECT_TRUE(view->hasImage());
  EXPECT_EQ(view->itemCount(AppleImageView::Detections), static_cast<int>(frame.apples.size()));
  int detectionRows = 0;  // the rows after them are ground-truth apples nothing found
  for (int row = 0; row < wb.table()->rowCount(); ++row)
    detectionRows += statusOf(*wb.table(), row, AppleWorkbench::kStatusColumn) != DetectionStatus::MissedTruth;
  EXPECT_EQ(detectionRows, static_cast<int>(frame.apples.size()));
  int inImage = 0;
  for (const auto& c : frame.circles) inImage += c.inImage;
  EXPECT_EQ(view->itemCount(AppleImageView::HoughCircles), inImage);
  EXPECT_EQ(view->itemCount(AppleImageView::GroundTruth), static_cast<int>(wb.annotations()->truth().apples.size()));
  EXPECT_EQ(view->itemCount(AppleImageView::ColourKept), 1);  // one tint image per filter
  // Layers toggle.
  view->setLayerVisible(AppleImageView::Detections, false);
  EXPECT_EQ(view->visibleItemCount(AppleImageView::Detections), 0);
  view->setLayerVisible(AppleImageView::Detections, true);
  EXPECT_EQ(view->visibleItemCount(AppleImageView::Detections), static_cast<int>(frame.apples.size()));
  EXPECT_FALSE(view->layerVisible(AppleImageView::DistanceKept));  // off by default: most of the image
  view->setLayerVisible(AppleImageView::DistanceKept, true);
  EXPECT_EQ(view->visibleItemCount(AppleImageView::DistanceKept), 1);
  // 3D: coloured by stage, a sphere per detection and per truth apple.
  EXPECT_TRUE(wb.cloudView()->hasPointColors());
  EXPECT_EQ(wb.cloudView()->sphereCount(), frame.apples.size() + wb.annotations()->truth().apples.size());
  wb.setStageColours(false);
  EXPECT_FALSE(wb.cloudView()->hasPointColors());
  // The paper's measures and a status line.
  EXPECT_TRUE(wb.metricsView()->toPlainText().contains("TPR"));
  EXPECT_TRUE(wb.metricsView()->toPlainText().contains("FPR"));
  ASSERT_FALSE(status.isEmpty());
  EXPECT_TRUE(status.last().at(0).toString().contains(QString("apples %1").arg(frame.apples.size())));
  // Clicking a table row selects the detection in the image.
  wb.table()->selectRow(2);
  EXPECT_EQ(wb.selectedDetection(), 2);
  EXPECT_EQ(view->highlightedDetection(), 2);
}

TEST(AppleWorkbench, AParameterChangeReRunsFromItsStageAndChangesTheDetections) {
  ensureApp();
  AppleWorkbench wb;
  wb.runner().setDebounceMs(10);
  openDemo(wb);
  ASSERT_GT(wb.lastSnapshot()->apples.size(), 0u);
  QSignalSpy done(&wb.runner(), &AppleRunner::finished);
  ASSERT_TRUE(wb.model()->set("min_cluster", 1000000));  // no cluster is that large
  ASSERT_TRUE(done.wait(30000));
  EXPECT_EQ(wb.lastSnapshot()->apples.size(), 0u);
  EXPECT_EQ(wb.imageView()->itemCount(AppleImageView::Detections), 0);
  EXPECT_EQ(wb.runner().lastFirstRecomputed(), apples::applePipeline().stageOf("min_cluster"));
  wb.undoStack()->undo();  // parameter changes are on the same undo stack
  ASSERT_TRUE(done.wait(30000));
  EXPECT_GT(wb.lastSnapshot()->apples.size(), 0u);
}

TEST(AppleWorkbench, DoubleClickOnAFruitAddsAnAppleAtItsCentre) {
  ensureApp();
  AppleWorkbench wb;
  wb.mainView()->resize(1400, 700);
  wb.mainView()->show();
  openDemo(wb);
  AppleImageView* view = wb.imageView();
  view->fitImage();
  QTest::qWait(20);
  // The demo tree again, for its pixel labels: a fully visible apple whose
  // centre pixel shows it and whose diameter is near the default one (the
  // centre is put one default radius behind the surface).
  AppleTreeOptions o;
  o.seed = 1;
  const SyntheticAppleFrame f = renderAppleTree(o);
  int pick = -1;
  for (std::size_t i = 0; i < f.truth.size(); ++i) {
    const AppleTruth& t = f.truth[i];
    const Eigen::Vector2d px = f.frame.intrinsics.project(t.centre);
    if (t.visibility != AppleVisibility::Full ||
        f.labels.at<int>(static_cast<int>(std::lround(px.y())), static_cast<int>(std::lround(px.x()))) != static_cast<int>(i) + 1)
      continue;
    if (pick < 0 || std::abs(t.diameter - wb.defaultDiameter()) < std::abs(f.truth[static_cast<std::size_t>(pick)].diameter - wb.defaultDiameter()))
      pick = static_cast<int>(i);
  }
  ASSERT_GE(pick, 0);
  const AppleTruth& truth = f.truth[static_cast<std::size_t>(pick)];
  ASSERT_LT(std::abs(truth.diameter - wb.defaultDiameter()), 0.01);
  const Eigen::Vector2d px = f.frame.intrinsics.project(truth.centre);
  const FrameTruth before = wb.annotations()->truth();
  const QPoint at = view->mapFromScene(AppleImageView::sceneAt(px.x(), px.y()));
  QTest::mouseDClick(view->viewport(), Qt::LeftButton, {}, at);
  const FrameTruth after = wb.annotations()->truth();
  ASSERT_EQ(after.apples.size(), before.apples.size() + 1);
  const AppleTruth& added = after.apples.back();
  EXPECT_LT((added.centre - truth.centre).norm(), 0.01);
  EXPECT_DOUBLE_EQ(added.diameter, wb.defaultDiameter());
  EXPECT_EQ(wb.selectedApple(), static_cast<int>(after.apples.size()) - 1);
  EXPECT_EQ(view->itemCount(AppleImageView::GroundTruth), static_cast<int>(after.apples.size()));
  wb.undoStack()->undo();
  EXPECT_EQ(wb.annotations()->truth(), before);
  wb.undoStack()->redo();
  EXPECT_EQ(wb.annotations()->truth(), after);
  // A press on a truth apple selects it; dragging moves nothing.
  const auto& first = before.apples.front();
  const Eigen::Vector2d p0 = f.frame.intrinsics.project(first.centre);
  const QPoint a0 = view->mapFromScene(AppleImageView::sceneAt(p0.x(), p0.y()));
  QTest::mousePress(view->viewport(), Qt::LeftButton, {}, a0);
  QTest::mouseMove(view->viewport(), a0 + QPoint(30, 10));
  QTest::mouseRelease(view->viewport(), Qt::LeftButton, {}, a0 + QPoint(30, 10));
  EXPECT_GE(wb.selectedApple(), 0);
  EXPECT_EQ(wb.annotations()->truth(), after);
}

TEST(AppleWorkbench, AnnotateKeysEditTheDocumentAndUndoRedoRestoreItExactly) {
  ensureApp();
  AppleWorkbench wb;
  openDemo(wb);
  QMenu menu;
  wb.populateAnnotateMenu(&menu);
  AnnotationDocument* doc = wb.annotations();
  QUndoStack* undo = wb.undoStack();
  const auto& det = wb.lastSnapshot()->apples;
  ASSERT_GE(det.size(), 2u);
  std::vector<FrameTruth> states{doc->truth()};
  const int steps0 = undo->index();

  wb.selectDetection(0);
  press(menu, QKeySequence(Qt::Key_G));  // accept: an apple at the detection
  ASSERT_EQ(doc->truth().apples.size(), states[0].apples.size() + 1);
  const AppleTruth& accepted = doc->truth().apples.back();
  // At the detection, as a sidecar keeps it (1 mm, 0.1 mm).
  Eigen::Vector3d centre = det[0].centre;
  roundVector3(centre, kMetreDecimals);
  EXPECT_EQ(accepted.centre, centre);
  EXPECT_DOUBLE_EQ(accepted.diameter, roundedForJson(det[0].diameter, kDiameterDecimals));
  EXPECT_EQ(accepted.visibility, AppleVisibility::Unknown);
  states.push_back(doc->truth());

  wb.selectDetection(1);
  press(menu, QKeySequence(Qt::Key_F));  // reject: a false-positive mark at its centre
  ASSERT_EQ(doc->truth().rejected.size(), states[1].rejected.size() + 1);
  EXPECT_EQ(doc->truth().rejected.back().object, "apple");
  Eigen::Vector3d rejectedAt = det[1].centre;
  roundVector3(rejectedAt, kMetreDecimals);
  EXPECT_EQ(doc->truth().rejected.back().position, rejectedAt);
  EXPECT_TRUE(wb.imageView()->detectionRejected(1));
  states.push_back(doc->truth());

  wb.selectApple(0);
  const double d0 = doc->truth().apples[0].diameter;
  press(menu, QKeySequence(Qt::Key_Plus));
  press(menu, QKeySequence(Qt::Key_Plus));
  press(menu, QKeySequence(Qt::Key_Minus));
  press(menu, QKeySequence(Qt::Key_BracketRight));
  EXPECT_NEAR(doc->truth().apples[0].diameter, d0 + 0.006, 1e-9);
  states.push_back(doc->truth());  // consecutive diameter changes of one apple: one step

  press(menu, QKeySequence(Qt::Key_Delete));
  EXPECT_EQ(doc->truth().apples.size(), states[3].apples.size() - 1);
  EXPECT_EQ(wb.selectedApple(), -1);
  states.push_back(doc->truth());
  ASSERT_EQ(undo->index() - steps0, 4);

  for (int i = static_cast<int>(states.size()) - 2; i >= 0; --i) {
    undo->undo();
    EXPECT_EQ(doc->truth(), states[static_cast<std::size_t>(i)]) << "undo to state " << i;
  }
  for (std::size_t i = 1; i < states.size(); ++i) {
    undo->redo();
    EXPECT_EQ(doc->truth(), states[i]) << "redo to state " << i;
  }
  // Nothing selected: the keys do nothing (and do not crash).
  wb.selectDetection(-1);
  wb.selectApple(-1);
  const int index = undo->index();
  for (int key : {Qt::Key_G, Qt::Key_F, Qt::Key_Delete, Qt::Key_Plus}) press(menu, QKeySequence(key));
  EXPECT_EQ(undo->index(), index);
}

TEST(AppleWorkbench, RunnerDebouncesAndDropsStaleResults) {
  ensureApp();
  AppleRunner runner;
  runner.setDebounceMs(30);
  QSignalSpy done(&runner, &AppleRunner::finished);
  AppleTreeOptions o;
  o.camera.width = 320;
  o.camera.height = 240;
  runner.setRgbd(std::make_shared<const RgbdFrame>(renderAppleTree(o).frame));
  auto params = apples::applePipeline().defaultParams();
  for (int i = 0; i < 5; ++i) runner.requestRun(params);  // a drag: one run
  ASSERT_TRUE(done.wait(30000));
  EXPECT_EQ(runner.runCount(), 1);
  runner.runNow(params);
  runner.runNow(params);  // supersedes the first: its result is dropped
  ASSERT_TRUE(done.wait(30000));
  QTest::qWait(50);
  EXPECT_EQ(runner.finishedCount(), 2);
  EXPECT_EQ(runner.discardedCount(), 1);
  EXPECT_EQ(runner.lastSnapshot()->generation, runner.generation());
  EXPECT_EQ(runner.lastFirstRecomputed(), -1);  // same parameters: every stage from the cache
}

TEST(AppleWorkbench, ViewStateAndExportsRoundTrip) {
  ensureApp();
  AppleWorkbench wb;
  openDemo(wb);
  wb.imageView()->setLayerVisible(AppleImageView::HoughCircles, false);
  wb.imageView()->setZoom(2.5);
  wb.setDefaultDiameter(0.08);
  const nlohmann::json state = wb.viewState();
  AppleWorkbench other;
  other.restoreViewState(state);
  EXPECT_FALSE(other.imageView()->layerVisible(AppleImageView::HoughCircles));
  EXPECT_NEAR(other.imageView()->zoom(), 2.5, 1e-9);
  EXPECT_DOUBLE_EQ(other.defaultDiameter(), 0.08);
  other.restoreViewState({{"layers", "nonsense"}, {"zoom", -3}});  // ignored, no crash
  EXPECT_NEAR(other.imageView()->zoom(), 2.5, 1e-9);

  const fs::path dir = fs::path(::testing::TempDir()) / "apple_exports";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const QString truthPath = QString::fromStdString((dir / "truth.json").string());
  ASSERT_TRUE(wb.exportTruth(truthPath));
  FrameTruth loaded = loadFrameTruth(truthPath.toStdString());
  loaded.frame = wb.annotations()->truth().frame;
  loaded.source = wb.annotations()->truth().source;
  EXPECT_EQ(loaded, wb.annotations()->truth());
  const QString report = QString::fromStdString((dir / "report.md").string());
  ASSERT_TRUE(wb.exportMetrics(report));
  std::ifstream in(report.toStdString());
  const std::string md((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(md.find("TPR"), std::string::npos);
  EXPECT_NE(md.find("report_image.png"), std::string::npos);
  EXPECT_TRUE(fs::exists(dir / "report_image.png"));
  const QString json = QString::fromStdString((dir / "report.json").string());
  ASSERT_TRUE(wb.exportMetrics(json));
  EXPECT_EQ(nlohmann::json::parse(std::ifstream(json.toStdString()))["provenance"]["pipeline"], "apples");
  QSignalSpy failed(&wb, &PipelineWorkbench::failed);
  EXPECT_FALSE(wb.exportMetrics(QString::fromStdString((dir / "report.docx").string())));
  EXPECT_EQ(failed.size(), 1);
}

TEST(AppleWorkbench, BadFramesReportInsteadOfCrashing) {
  ensureApp();
  AppleWorkbench wb;
  QSignalSpy failed(&wb, &PipelineWorkbench::failed);
  wb.setFrame(LoadedFrame{});  // neither images nor a cloud
  EXPECT_EQ(failed.size(), 1);
  EXPECT_FALSE(wb.addAppleAt(10, 10));  // nothing has run

  // An unorganized cloud: no image, the 3D view still gets it.
  auto cloud = std::make_shared<PointCloud>();
  for (int i = 0; i < 500; ++i) {
    cloud->points.emplace_back(0.001f * i, 0.0f, 1.0f);
    cloud->rgb.push_back(0xC02020);
  }
  cloud->setUnorganized();
  LoadedFrame f;
  f.path = "unorganized";
  f.cloud = cloud;
  QSignalSpy done(&wb.runner(), &AppleRunner::finished);
  wb.setFrame(f);
  ASSERT_TRUE(done.wait(30000));
  EXPECT_FALSE(wb.imageView()->hasImage());
  EXPECT_EQ(wb.cloudView()->pointCount(), 500u);
  const int before = static_cast<int>(failed.size());
  EXPECT_FALSE(wb.addAppleAt(10, 0));  // no depth image, no intrinsics
  EXPECT_EQ(static_cast<int>(failed.size()), before + 1);

  // An RGB-D frame whose images disagree in size: reported by the run.
  auto bad = std::make_shared<RgbdFrame>();
  bad->color = cv::Mat(10, 10, CV_8UC3, cv::Scalar(0, 0, 200));
  bad->depth = cv::Mat(5, 5, CV_16UC1, cv::Scalar(1000));
  bad->intrinsics = {100, 100, 5, 5, 10, 10, 0.001};
  LoadedFrame g;
  g.path = "bad";
  g.rgbd = bad;
  g.cloud = cloud;
  QSignalSpy reported(&wb, &PipelineWorkbench::failed);
  wb.setFrame(g);
  ASSERT_TRUE(reported.wait(30000));
}

TEST(AppleWorkbench, ColourImagesOpenAsRgbdFramesByTheNamingRule) {
  ensureApp();
  const fs::path dir = fs::path(::testing::TempDir()) / "apple_loader";
  fs::remove_all(dir);
  fs::create_directories(dir);
  AppleTreeOptions o;
  o.camera.width = 320;
  o.camera.height = 240;
  const SyntheticAppleFrame f = renderAppleTree(o);
  ASSERT_TRUE(cv::imwrite((dir / "tree.png").string(), f.frame.color));
  ASSERT_TRUE(cv::imwrite((dir / "tree_depth.png").string(), f.frame.depth));
  const auto& k = f.frame.intrinsics;
  std::ofstream((dir / "tree.intrinsics.json").string())
      << nlohmann::json{{"fx", k.fx}, {"fy", k.fy}, {"cx", k.cx}, {"cy", k.cy}, {"width", k.width}, {"height", k.height}};
  CloudLoader loader;
  QSignalSpy loaded(&loader, &CloudLoader::loaded);
  loader.load(QString::fromStdString((dir / "tree.png").string()));
  ASSERT_TRUE(loaded.wait(30000));
  const auto frame = loaded.at(0).at(0).value<LoadedFrame>();
  ASSERT_TRUE(frame.rgbd);
  ASSERT_TRUE(frame.cloud);
  EXPECT_EQ(frame.cloud->width, 320u);
  EXPECT_EQ(frame.cloud->height, 240u);
  EXPECT_TRUE(frame.truthPath.endsWith("tree.truth.json"));
  AppleWorkbench wb;
  QSignalSpy done(&wb.runner(), &AppleRunner::finished);
  wb.setFrame(frame);
  ASSERT_TRUE(done.wait(30000));
  EXPECT_TRUE(wb.imageView()->hasImage());
  EXPECT_GT(wb.lastSnapshot()->apples.size(), 0u);

  // An image without its depth: one message naming the file, no frame.
  fs::remove(dir / "tree_depth.png");
  QSignalSpy failed(&loader, &CloudLoader::failed);
  loader.load(QString::fromStdString((dir / "tree.png").string()));
  ASSERT_TRUE(failed.wait(30000));
  EXPECT_TRUE(failed.at(0).at(0).toString().contains("tree"));
}

// "The truth labels every fruit" is part of the frame's ground truth: the
// menu's check box edits the document (one undo step) and follows it back,
// and the metrics stop counting false positives when it is off.
TEST(AppleWorkbench, TruthCompletenessIsAnUndoableAnnotation) {
  ensureApp();
  AppleWorkbench wb;
  openDemo(wb);
  QMenu menu;
  wb.populateAnnotateMenu(&menu);
  QAction* every = nullptr;
  for (QAction* a : menu.actions())
    if (a->isCheckable() && a->text().contains("every")) every = a;
  ASSERT_NE(every, nullptr);
  AnnotationDocument* doc = wb.annotations();
  ASSERT_TRUE(doc->truth().exhaustive);
  EXPECT_TRUE(every->isChecked());
  const int before = wb.undoStack()->count();
  every->setChecked(false);
  EXPECT_FALSE(doc->truth().exhaustive);
  EXPECT_EQ(wb.undoStack()->count(), before + 1);
  wb.undoStack()->undo();
  EXPECT_TRUE(doc->truth().exhaustive);
  EXPECT_TRUE(every->isChecked());  // the check box follows the document
}

#ifdef ORCHARD_CLI
// The frame list is scored as a dataset in the background, under the frame's
// own tables, and follows parameter changes.
TEST(AppleWorkbench, DatasetMetricsFollowTheFrameListAndParameters) {
  ensureApp();
  const std::string dir = ::testing::TempDir() + "/apple_wb_dataset";
  std::filesystem::remove_all(dir);
  QStringList frames;
  for (int seed : {1, 2}) {
    const auto r = orchard::testing::runCli(
        ORCHARD_CLI, "synth apples --seed " + std::to_string(seed) + " --name t" + std::to_string(seed) + " --out " + dir);
    ASSERT_EQ(r.status, 0) << r.output;
    frames << QString::fromStdString(dir + "/t" + std::to_string(seed) + "_C.png");
  }
  AppleWorkbench wb;
  openDemo(wb);
  wb.setFrames(frames);
  // The dataset's part of the Metrics tab (the frame's own tables come first).
  const auto datasetText = [&wb] {
    const QString all = wb.metricsView()->toPlainText();
    const int at = all.indexOf("Whole dataset");
    return at < 0 ? QString() : all.mid(at);
  };
  const auto waitFor = [&](const QString& needle) {
    for (int i = 0; i < 6000 && !datasetText().contains(needle); ++i) QTest::qWait(10);
    return datasetText().contains(needle);
  };
  ASSERT_TRUE(waitFor("Whole dataset (2 of 2 frames annotated)")) << wb.metricsView()->toPlainText().toStdString();
  EXPECT_FALSE(datasetText().contains("Detections: 0;")) << datasetText().toStdString();
  ASSERT_TRUE(wb.model()->set("min_cluster", 1000000));  // nothing is big enough: no apple anywhere
  ASSERT_TRUE(waitFor("Detections: 0;")) << datasetText().toStdString();
}
#endif
