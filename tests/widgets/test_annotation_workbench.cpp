// Annotating in the trunk workbench: the views' gestures and the menu keys
// edit the document, undo/redo restore it exactly, edits autosave; and the
// scripted round trip -- annotate a synthetic scene from its detections
// through the GUI classes, export, reload with the CLI -- scores exactly as
// the synthetic ground truth does.
#include <gtest/gtest.h>

#include "widgets/test_app.h"
#include "cli_run.h"

#include <QAction>
#include <QFile>
#include <QMenu>
#include <QSignalSpy>
#include <QTest>
#include <QUndoStack>
#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sys/wait.h>

#include "common/annotation_document.h"
#include "trunks/annotation_tool.h"
#include "trunks/trunk_eval.h"
#include "io/cloud_io.h"
#include "trunks/polar_view.h"
#include "trunks/top_down_view.h"
#include "synth/orchard_scene.h"
#include "trunks/trunk_workbench.h"
#include "trunks/trunk_batch.h"

using namespace orchard;
using namespace orchard::gui;
using orchard::gui::testing::ensureApp;
namespace fs = std::filesystem;

namespace {

struct Scene {
  QString cloudPath;
  std::shared_ptr<const PointCloud> cloud;
  FrameTruth truth;  // the generator's
  std::string truthPath;
};

Scene writeScene(const std::string& dirName, int seed) {
  const fs::path dir = fs::path(::testing::TempDir()) / dirName;
  fs::remove_all(dir);
  fs::create_directories(dir);
  OrchardSceneOptions o;
  o.seed = static_cast<std::uint64_t>(seed);
  o.cameraYawDeg = 20;
  o.camera.width = 640;
  o.camera.height = 360;
  SyntheticFrame f = renderOrchard(o);
  Scene s;
  s.cloudPath = QString::fromStdString((dir / "scene.pcd").string());
  saveCloud(f.cloud, s.cloudPath.toStdString());
  s.cloud = std::make_shared<const PointCloud>(std::move(f.cloud));
  s.truth = f.truth;
  s.truthPath = (fs::path(::testing::TempDir()) / (dirName + "_synthetic_truth.json")).string();
  saveFrameTruth(s.truth, s.truthPath);
  return s;
}

// Loads the frame into the workbench and waits for the first run.
void open(TrunkWorkbench& wb, const Scene& s) {
  QSignalSpy done(&wb.runner(), &TrunkRunner::finished);
  LoadedFrame f;
  f.path = s.cloudPath;
  f.cloud = s.cloud;
  f.truthPath = QString::fromStdString(sidecarPathFor(s.cloudPath.toStdString()));
  wb.setFrame(f);
  ASSERT_TRUE(done.wait(60000));
  QTest::qWait(20);
}

QAction* actionFor(QMenu& menu, const QKeySequence& key) {
  for (QAction* a : menu.actions())
    if (a->shortcut() == key) return a;
  return nullptr;
}

#ifdef ORCHARD_CLI
std::string cli(const std::string& args, int* status) {
  const auto run = orchard::testing::runCli(ORCHARD_CLI, args);
  *status = run.status;
  return run.output;
}
#endif

// Evaluations compared by what they measure: the index lists name entries of
// different truth lists (the annotation holds only what matters), so they
// are compared by length.
nlohmann::json measured(nlohmann::json e) {
  for (const char* list : {"missed", "false_positives"}) e[list] = e[list].size();
  return e;
}

}  // namespace

TEST(AnnotationWorkbench, ViewGesturesAndKeysEditTheDocumentAndUndoRestoresIt) {
  ensureApp();
  const Scene scene = writeScene("annot_views", 3);
  TrunkWorkbench wb;
  wb.mainView()->resize(1200, 600);
  wb.mainView()->show();
  open(wb, scene);
  AnnotationDocument* doc = wb.annotations();
  QUndoStack* undo = wb.undoStack();
  const FrameTruth start = doc->truth();
  ASSERT_TRUE(start.trunks.empty());  // no sidecar yet
  PolarView* polar = wb.polarView();
  polar->fitImage();
  QTest::qWait(20);

  // Double-click on the polar image adds a trunk where the click is.
  const QPoint at = polar->mapFromScene(polar->sceneAt(4.0, 0.5));
  QTest::mouseDClick(polar->viewport(), Qt::LeftButton, {}, at);
  ASSERT_EQ(doc->truth().trunks.size(), 1u);
  const QPointF added(doc->truth().trunks[0].x, doc->truth().trunks[0].y);
  EXPECT_NEAR(added.x(), 4.0, 0.3);
  EXPECT_NEAR(added.y(), 0.5, 0.3);
  EXPECT_TRUE(QFile::exists(doc->autosavePath()));  // autosaved at once
  const FrameTruth afterAdd = doc->truth();

  // Press on it and drag: one move, one undo step.
  const QPoint from = polar->mapFromScene(polar->sceneAt(added.x(), added.y()));
  const QPoint to = polar->mapFromScene(polar->sceneAt(5.0, -0.5));
  QTest::mousePress(polar->viewport(), Qt::LeftButton, {}, from);
  QMouseEvent move(QEvent::MouseMove, QPointF((from + to) / 2), polar->viewport()->mapToGlobal(QPointF((from + to) / 2)),
                   Qt::NoButton, Qt::LeftButton, {});
  QApplication::sendEvent(polar->viewport(), &move);
  QMouseEvent move2(QEvent::MouseMove, QPointF(to), polar->viewport()->mapToGlobal(QPointF(to)), Qt::NoButton,
                    Qt::LeftButton, {});
  QApplication::sendEvent(polar->viewport(), &move2);
  QTest::mouseRelease(polar->viewport(), Qt::LeftButton, {}, to);
  ASSERT_EQ(doc->truth().trunks.size(), 1u);
  EXPECT_NEAR(doc->truth().trunks[0].x, 5.0, 0.3);
  EXPECT_NEAR(doc->truth().trunks[0].y, -0.5, 0.3);
  EXPECT_EQ(undo->count(), 2);  // add + one merged move
  const FrameTruth afterMove = doc->truth();

  // The Annotate menu's single keys act on the selection.
  QMenu menu;
  wb.populateAnnotateMenu(&menu);
  ASSERT_NE(actionFor(menu, QKeySequence(Qt::Key_Plus)), nullptr);
  actionFor(menu, QKeySequence(Qt::Key_Plus))->trigger();
  EXPECT_NEAR(doc->truth().trunks[0].diameter, wb.annotationTool()->defaultDiameter(), 1e-12);
  EXPECT_NEAR(doc->truth().trunks[0].diameter, afterMove.trunks[0].diameter + 0.01, 1e-9);
  const FrameTruth afterGrow = doc->truth();
  actionFor(menu, QKeySequence(Qt::Key_Delete))->trigger();
  EXPECT_TRUE(doc->truth().trunks.empty());
  const FrameTruth afterDelete = doc->truth();

  // Accept (G) and reject (F) the detections selected in the linked views.
  const auto& dets = wb.lastSnapshot()->selection.detections;
  ASSERT_GE(dets.size(), 2u);
  emit polar->detectionSelected(0);
  actionFor(menu, QKeySequence(Qt::Key_G))->trigger();
  ASSERT_EQ(doc->truth().trunks.size(), 1u);
  // At the detection, to the millimetre a sidecar keeps.
  EXPECT_DOUBLE_EQ(doc->truth().trunks[0].x, roundedForJson(dets[0].x, kMetreDecimals));
  const FrameTruth afterAccept = doc->truth();
  emit polar->detectionSelected(1);
  actionFor(menu, QKeySequence(Qt::Key_F))->trigger();
  ASSERT_EQ(doc->truth().rejected.size(), 1u);
  EXPECT_DOUBLE_EQ(doc->truth().rejected[0].position.x(), roundedForJson(dets[1].x, kMetreDecimals));
  const FrameTruth end = doc->truth();

  // Undo walks back through every state exactly, redo forward again.
  const std::vector<const FrameTruth*> states{&start, &afterAdd, &afterMove, &afterGrow, &afterDelete, &afterAccept, &end};
  ASSERT_EQ(undo->count(), static_cast<int>(states.size()) - 1);
  for (int i = static_cast<int>(states.size()) - 2; i >= 0; --i) {
    undo->undo();
    EXPECT_TRUE(doc->truth() == *states[static_cast<std::size_t>(i)]) << "undo to state " << i;
  }
  for (std::size_t i = 1; i < states.size(); ++i) {
    undo->redo();
    EXPECT_TRUE(doc->truth() == *states[i]) << "redo to state " << i;
  }

  // Committing writes the sidecar, which a new document reads back equal.
  ASSERT_TRUE(wb.commitAnnotations());
  EXPECT_TRUE(loadFrameTruth(sidecarPathFor(scene.cloudPath.toStdString())) == end);
}

TEST(AnnotationWorkbench, ScriptedRoundTripScoresLikeTheSyntheticTruth) {
  ensureApp();
  const Scene scene = writeScene("annot_roundtrip", 4);
  const std::string sidecar = sidecarPathFor(scene.cloudPath.toStdString());
  TrunkWorkbench wb;
  open(wb, scene);
  AnnotationTool* tool = wb.annotationTool();
  AnnotationDocument* doc = wb.annotations();
  const auto& dets = wb.lastSnapshot()->selection.detections;

  // What a careful annotator would do, decided here from the synthetic truth:
  // accept each true detection and drag it onto the trunk, mark the false
  // ones, add the trunks nothing found, and hide what the sensor cannot see.
  const TrunkEvaluation reference = evaluateTrunks(trunks::acceptedTrunks(dets), scene.truth);
  std::vector<int> acceptedIndex;  // accepted detection k -> index into dets
  for (int i = 0; i < static_cast<int>(dets.size()); ++i)
    if (dets[static_cast<std::size_t>(i)].accepted) acceptedIndex.push_back(i);
  std::vector<bool> annotated(scene.truth.trunks.size(), false);
  const auto place = [&](int truthIndex) {
    const TrunkTruth& t = scene.truth.trunks[static_cast<std::size_t>(truthIndex)];
    const int last = static_cast<int>(doc->truth().trunks.size()) - 1;
    tool->selectTruth(last);
    ASSERT_TRUE(tool->press(doc->truth().trunks[static_cast<std::size_t>(last)].x,
                            doc->truth().trunks[static_cast<std::size_t>(last)].y, 0.05));
    tool->drag(t.x, t.y);
    tool->release();
    ASSERT_TRUE(doc->setTrunkDiameter(last, t.diameter));
    if (!t.visible) tool->toggleSelectedVisible();
    annotated[static_cast<std::size_t>(truthIndex)] = true;
  };
  for (const auto* matches : {&reference.matches, &reference.ignoredMatches})
    for (const TrunkMatch& m : *matches) {
      ASSERT_TRUE(tool->acceptDetection(acceptedIndex[static_cast<std::size_t>(m.detection)]));
      place(m.truth);
    }
  for (int fp : reference.falsePositives) ASSERT_TRUE(tool->rejectDetection(acceptedIndex[static_cast<std::size_t>(fp)]));
  for (int miss : reference.missed) {
    const TrunkTruth& t = scene.truth.trunks[static_cast<std::size_t>(miss)];
    tool->addAt(t.x + 0.3, t.y);  // a click near it, then dragged onto it
    place(miss);
  }
  ASSERT_GT(reference.matches.size(), 0u);

  // Export as JSON (loads back as ground truth) and CSV; commit the sidecar.
  const std::string exported = (fs::path(::testing::TempDir()) / "annot_roundtrip_export.json").string();
  ASSERT_TRUE(wb.exportTruth(QString::fromStdString(exported)));
  ASSERT_TRUE(wb.exportTruth(QString::fromStdString(exported + ".csv")));
  ASSERT_TRUE(wb.commitAnnotations());
  const FrameTruth reloaded = loadFrameTruth(exported);
  EXPECT_TRUE(reloaded == loadFrameTruth(sidecar));
  EXPECT_TRUE(nlohmann::json::parse(std::ifstream(exported)).contains("provenance"));

  // Scores on the annotation equal the scores on the generator's truth as a
  // sidecar keeps it (to the millimetre), band by band, position errors included.
  const TrunkEvaluation annotatedEval = evaluateTrunks(trunks::acceptedTrunks(dets), reloaded);
  const TrunkEvaluation referenceAsSaved = evaluateTrunks(trunks::acceptedTrunks(dets), sidecarForm(scene.truth));
  EXPECT_EQ(measured(nlohmann::json::parse(evaluationJson(annotatedEval))),
            measured(nlohmann::json::parse(evaluationJson(referenceAsSaved))));
  EXPECT_NEAR(annotatedEval.errorMean(), reference.errorMean(), 0.001);

#ifdef ORCHARD_CLI
  // The same through the CLI: the dataset folder (frame + sidecar) against
  // the frame with the synthetic truth, same parameters and seed.
  int status = 0;
  const std::string a = (fs::path(::testing::TempDir()) / "annot_rt_a.json").string();
  const std::string b = (fs::path(::testing::TempDir()) / "annot_rt_b.json").string();
  std::string out = cli("eval " + fs::path(scene.cloudPath.toStdString()).parent_path().string() + " --metrics " + a, &status);
  ASSERT_EQ(status, 0) << out;
  out = cli("eval " + scene.cloudPath.toStdString() + " --gt " + scene.truthPath + " --metrics " + b, &status);
  ASSERT_EQ(status, 0) << out;
  const auto ja = nlohmann::json::parse(std::ifstream(a)), jb = nlohmann::json::parse(std::ifstream(b));
  EXPECT_EQ(measured(ja["total"]), measured(jb["total"]));
  EXPECT_EQ(ja["total"]["bands"].back()["true_positives"], reference.bands.back().truePositives);
#endif
}

// The top-down view shares the gestures: double-click adds at true scale,
// a drag moves.
TEST(AnnotationWorkbench, TopDownViewAddsAndMovesTrunksAtTrueScale) {
  ensureApp();
  const Scene scene = writeScene("annot_topdown", 5);
  TrunkWorkbench wb;
  wb.mainView()->resize(1200, 600);
  wb.mainView()->show();
  open(wb, scene);
  TopDownView* view = wb.topDownView();
  view->fitInView(QRectF(-6, -8, 12, 8), Qt::KeepAspectRatio);
  QTest::qWait(20);
  const QPoint at = view->mapFromScene(TopDownView::sceneAt(3.0, 1.0));
  QTest::mouseDClick(view->viewport(), Qt::LeftButton, {}, at);
  AnnotationDocument* doc = wb.annotations();
  ASSERT_EQ(doc->truth().trunks.size(), 1u);
  EXPECT_NEAR(doc->truth().trunks[0].x, 3.0, 0.05);
  EXPECT_NEAR(doc->truth().trunks[0].y, 1.0, 0.05);
  const QPoint to = view->mapFromScene(TopDownView::sceneAt(3.5, 0.2));
  QTest::mousePress(view->viewport(), Qt::LeftButton, {}, at);
  QMouseEvent move(QEvent::MouseMove, QPointF(to), view->viewport()->mapToGlobal(QPointF(to)), Qt::NoButton,
                   Qt::LeftButton, {});
  QApplication::sendEvent(view->viewport(), &move);
  QTest::mouseRelease(view->viewport(), Qt::LeftButton, {}, to);
  EXPECT_NEAR(doc->truth().trunks[0].x, 3.5, 0.05);
  EXPECT_NEAR(doc->truth().trunks[0].y, 0.2, 0.05);
  EXPECT_EQ(wb.undoStack()->count(), 2);
  EXPECT_EQ(view->truthItemCount(), 1);
}
