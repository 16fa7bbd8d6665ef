// The stereo pipeline in the workbench: it runs on its synthetic pair and the
// image views draw the mask and the truth's outline (checked on the pixels);
// a matcher change re-runs only the disparity; mask annotation (brush,
// polygon, flood fill) is one undo step per gesture, undo/redo restore the
// exact mask, an autosaved mask survives a crash, and the metrics follow the
// mask.
#include <gtest/gtest.h>

#include "widgets/test_app.h"

#include <QSignalSpy>
#include <QTest>
#include <QUndoStack>
#include <filesystem>
#include <opencv2/imgproc.hpp>

#include "annotation/frame_truth.h"
#include "common/annotation_document.h"
#include "common/metrics_panel.h"
#include "common/param_model.h"
#include "common/workbench.h"
#include "framework/atomic_file.h"
#include "registry/pipelines.h"
#include "stereo/stereo_image_view.h"
#include "stereo/stereo_scenes.h"
#include "stereo/stereo_truth_json.h"
#include "stereo/stereo_workbench.h"

using namespace orchard;
using namespace orchard::gui;
using orchard::gui::testing::ensureApp;
namespace fs = std::filesystem;

namespace {

bool waitRun(StereoWorkbench& wb, QSignalSpy& done) { return done.wait(60000); }

void openDemo(StereoWorkbench& wb) {
  QSignalSpy done(&wb.runner(), &StereoRunner::finished);
  wb.setFrame(wb.demoFrame());
  ASSERT_TRUE(waitRun(wb, done));
  QTest::qWait(10);
}

// A synthetic pair written to disk in the ISCC layout, opened as the GUI does.
LoadedFrame fileFrame(const std::string& dir) {
  fs::remove_all(dir);
  orchard::stereo::StereoTrunkOptions o;
  o.seed = 5;
  const std::string first = orchard::stereo::writeStereoScene(orchard::stereo::renderStereoTrunk(o), dir, "w");
  const PipelineInterface& p = pipelineById("stereo");
  LoadedFrame f;
  f.path = QString::fromStdString(first);
  f.input = p.openFrame(first);
  f.truth = p.truthBeside(first, nullptr);
  f.truthPath = QString::fromStdString(sidecarPathFor(first));
  return f;
}

bool same(const cv::Mat& a, const cv::Mat& b) {
  return a.size() == b.size() && a.type() == b.type() && cv::countNonZero(a != b) == 0;
}

int rowOf(MetricsPanel& m, const QString& name) {
  for (int r = 0; r < m.rowCount(MetricsPanel::Section::Frame); ++r)
    if (m.rowName(MetricsPanel::Section::Frame, r) == name) return r;
  return -1;
}

// The widget's pixel at image pixel (u, v).
QRgb pixelAt(StereoImageView& v, double u, double w) {
  const QImage shot = v.grab().toImage();
  const QPointF p = v.widgetAt({u + 0.5, w + 0.5});
  return shot.pixel(static_cast<int>(p.x()), static_cast<int>(p.y()));
}

}  // namespace

TEST(StereoWorkbench, IsRegisteredBetweenTheTrunksAndTheApples) {
  ensureApp();
  const auto all = makeWorkbenches();
  ASSERT_GE(all.size(), 4u);  // trunks, stereo, (the stereo-trunks chain,) apples, convex
  EXPECT_EQ(all[1]->name(), "stereo");
  std::size_t specs = 0;
  for (const auto& g : all[1]->paramGroups()) specs += g.specs.size();
  EXPECT_EQ(specs, all[1]->model()->params().specs().size());
}

TEST(StereoWorkbench, DrawsTheMaskTintAndTheTruthOutlineOnThePixels) {
  ensureApp();
  StereoWorkbench wb;
  wb.mainView()->resize(1200, 900);
  wb.mainView()->show();
  openDemo(wb);
  ASSERT_TRUE(wb.lastSnapshot());
  StereoImageView& left = *wb.imageView(0);
  ASSERT_TRUE(left.hasImage());
  // A pixel inside both the truth and the detected trunk is tinted green;
  // the same pixel with the mask layer off is the bark's dark brown.
  const cv::Mat truth = wb.truthMask(0), found = wb.lastSnapshot()->seg[0].mask;
  cv::Mat both = truth & found;
  cv::erode(both, both, cv::Mat(), {-1, -1}, 4);
  std::vector<cv::Point> inside;
  cv::findNonZero(both, inside);
  ASSERT_FALSE(inside.empty());
  const cv::Point p = inside[inside.size() / 2];
  // The boxes and the border row are drawn over the image: off for this pixel.
  left.setLayerVisible(StereoImageView::Boxes, false);
  left.setLayerVisible(StereoImageView::ContinuityCut, false);
  const QRgb tinted = pixelAt(left, p.x, p.y);
  left.setLayerVisible(StereoImageView::Mask, false);
  const QRgb plain = pixelAt(left, p.x, p.y);

  EXPECT_GT(qGreen(tinted), qGreen(plain) + 40) << "mask tint";
  EXPECT_LT(qGreen(plain), 110);
  // The truth's outline is blue.
  const QImage composed = left.composed();
  int blue = 0;
  for (int y = 0; y < composed.height(); ++y)
    for (int x = 0; x < composed.width(); ++x) blue += composed.pixel(x, y) == QColor(40, 120, 255).rgb();
  EXPECT_GT(blue, 200);
  left.setLayerVisible(StereoImageView::Truth, false);
  EXPECT_NE(left.composed().pixel(0, 0), 0u);
  int blueAfter = 0;
  const QImage c2 = left.composed();
  for (int y = 0; y < c2.height(); ++y)
    for (int x = 0; x < c2.width(); ++x) blueAfter += c2.pixel(x, y) == QColor(40, 120, 255).rgb();
  EXPECT_EQ(blueAfter, 0);
}

TEST(StereoWorkbench, AMatcherChangeRerunsOnlyTheDisparity) {
  ensureApp();
  StereoWorkbench wb;
  openDemo(wb);
  QSignalSpy done(&wb.runner(), &StereoRunner::finished);
  const int matcher = wb.model()->params().spec("matcher").choices.size() > 1 ? 1 : 0;
  ASSERT_TRUE(wb.model()->set("matcher", matcher));
  ASSERT_TRUE(waitRun(wb, done));
  const auto& report = wb.lastSnapshot()->report;
  EXPECT_EQ(report.stages[static_cast<std::size_t>(report.firstRecomputed)].id, "disparity");
  EXPECT_EQ(wb.lastSnapshot()->matcher, wb.model()->params().spec("matcher").choices[static_cast<std::size_t>(matcher)]);
}

TEST(StereoWorkbench, ABrushStrokeIsOneUndoStepAndUndoRedoRestoreTheExactMask) {
  ensureApp();
  StereoWorkbench wb;
  wb.mainView()->resize(1200, 900);
  wb.mainView()->show();
  openDemo(wb);
  const cv::Mat before = wb.truthMask(0).clone();
  const int index = wb.undoStack()->index();
  StereoImageView& v = *wb.imageView(0);
  wb.setTool(static_cast<int>(StereoImageView::Tool::Brush));
  // A drag across the sky: many mouse moves, one stroke.
  QTest::mousePress(&v, Qt::LeftButton, {}, v.widgetAt({20, 20}).toPoint());
  for (int x = 25; x <= 120; x += 5) {
    QMouseEvent move(QEvent::MouseMove, v.widgetAt({double(x), 20}), v.mapToGlobal(v.widgetAt({double(x), 20})),
                     Qt::NoButton, Qt::LeftButton, Qt::NoModifier);
    QApplication::sendEvent(&v, &move);
  }
  QTest::mouseRelease(&v, Qt::LeftButton, {}, v.widgetAt({120, 20}).toPoint());
  EXPECT_EQ(wb.undoStack()->index(), index + 1);
  const cv::Mat after = wb.truthMask(0).clone();
  EXPECT_GT(cv::countNonZero(after) - cv::countNonZero(before), 90 * 5);  // a stroke ~100 px long, radius 6
  EXPECT_EQ(after.at<uchar>(20, 70), 255);
  wb.undoStack()->undo();
  EXPECT_TRUE(same(wb.truthMask(0), before));
  wb.undoStack()->redo();
  EXPECT_TRUE(same(wb.truthMask(0), after));
  // The eraser takes it away again, one more step.
  ASSERT_TRUE(wb.brushStroke(0, {QPoint(20, 20), QPoint(120, 20)}, 8, true));
  EXPECT_EQ(wb.undoStack()->index(), index + 2);
  EXPECT_EQ(wb.truthMask(0).at<uchar>(20, 70), 0);
}

TEST(StereoWorkbench, APolygonAndAFloodFillAreOneUndoStepEach) {
  ensureApp();
  StereoWorkbench wb;
  wb.mainView()->resize(1200, 900);
  wb.mainView()->show();
  openDemo(wb);
  ASSERT_TRUE(wb.clearMask(0));
  const int index = wb.undoStack()->index();
  StereoImageView& v = *wb.imageView(0);
  wb.setTool(static_cast<int>(StereoImageView::Tool::Polygon));
  for (QPointF q : {QPointF(10, 10), QPointF(60, 10), QPointF(60, 50)}) QTest::mouseClick(&v, Qt::LeftButton, {}, v.widgetAt(q).toPoint());
  QTest::mouseDClick(&v, Qt::LeftButton, {}, v.widgetAt({10, 50}).toPoint());
  EXPECT_EQ(wb.undoStack()->index(), index + 1);
  const int polygonArea = cv::countNonZero(wb.truthMask(0));
  EXPECT_NEAR(polygonArea, 50 * 40, 300);
  wb.undoStack()->undo();
  EXPECT_EQ(cv::countNonZero(wb.truthMask(0)), 0);
  wb.undoStack()->redo();

  // Flood fill: a click on the segmented trunk takes its region.
  const cv::Mat seg = wb.lastSnapshot()->seg[0].mask;
  std::vector<cv::Point> on;
  cv::findNonZero(seg, on);
  ASSERT_FALSE(on.empty());
  wb.setTool(static_cast<int>(StereoImageView::Tool::Fill));
  const cv::Point p = on[on.size() / 2];
  QTest::mouseClick(&v, Qt::LeftButton, {}, v.widgetAt({p.x + 0.5, p.y + 0.5}).toPoint());
  EXPECT_EQ(wb.undoStack()->index(), index + 2);
  EXPECT_GT(cv::countNonZero(wb.truthMask(0)), polygonArea + cv::countNonZero(seg) / 2);
  // A click outside the segmentation changes nothing and adds no step.
  EXPECT_FALSE(wb.floodFill(0, QPoint(2, 2)) && wb.truthMask(0).at<uchar>(2, 2) == 0);
  wb.undoStack()->undo();
  EXPECT_EQ(cv::countNonZero(wb.truthMask(0)), polygonArea);
}

TEST(StereoWorkbench, AnAutosavedMaskSurvivesACrash) {
  ensureApp();
  const std::string dir = ::testing::TempDir() + "/stereo_wb_crash";
  const LoadedFrame f = fileFrame(dir);
  cv::Mat edited;
  std::string autosave;
  std::vector<std::pair<std::string, std::string>> maskFiles;
  {
    StereoWorkbench wb;
    QSignalSpy done(&wb.runner(), &StereoRunner::finished);
    wb.setFrame(f);
    ASSERT_TRUE(done.wait(60000));
    ASSERT_TRUE(wb.brushStroke(0, {QPoint(5, 5), QPoint(80, 5)}, 4, false));
    edited = wb.truthMask(0).clone();
    const QString as = wb.annotations()->autosavePath();
    ASSERT_TRUE(QFile::exists(as));
    autosave = readFile(as.toStdString());
    for (const auto& e : fs::directory_iterator(dir))
      if (e.path().string().find(".autosave") != std::string::npos || e.path().string().find("-mask.png") != std::string::npos)
        maskFiles.emplace_back(e.path().string(), readFile(e.path().string()));
  }  // the destructor commits; put back what a crash would have left: the autosave, no sidecar
  fs::remove(f.truthPath.toStdString());
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().string().find("-mask.png") != std::string::npos) fs::remove(e.path());
  for (const auto& [path, bytes] : maskFiles) writeFileAtomically(path, bytes);
  writeFileAtomically(AnnotationDocument::autosavePathFor(f.truthPath).toStdString(), autosave);

  StereoWorkbench again;
  QSignalSpy recovered(again.annotations(), &AnnotationDocument::recovered);
  QSignalSpy done(&again.runner(), &StereoRunner::finished);
  again.setFrame(f);
  ASSERT_TRUE(done.wait(60000));
  EXPECT_EQ(recovered.count(), 1);
  EXPECT_TRUE(same(again.truthMask(0), edited));
  // Committed: the sidecar and its mask PNG, which load back to the same mask;
  // the autosave and the masks written beside it are gone.
  ASSERT_TRUE(again.commitAnnotations());
  const FrameTruth back = loadFrameTruth(f.truthPath.toStdString());
  EXPECT_TRUE(same(back.stereo.left, edited));
  for (const auto& e : fs::directory_iterator(dir))
    EXPECT_EQ(e.path().string().find(".autosave"), std::string::npos) << e.path();
  for (const bool left : {true, false})
    EXPECT_FALSE(fs::exists(orchard::stereo::defaultMaskFile(
        AnnotationDocument::autosavePathFor(f.truthPath).toStdString(), left)));
}

TEST(StereoWorkbench, TheMetricsChangeWhenTheMaskDoes) {
  ensureApp();
  StereoWorkbench wb;
  openDemo(wb);
  MetricsPanel& m = *wb.metricsPanel();
  const int left = rowOf(m, "Left");
  ASSERT_GE(left, 0);
  const QString before = m.cellText(MetricsPanel::Section::Frame, left, "tpr");
  ASSERT_TRUE(wb.brushStroke(0, {QPoint(5, 200), QPoint(380, 200)}, 20, false));  // a band of grass as "trunk"
  const QString after = m.cellText(MetricsPanel::Section::Frame, rowOf(m, "Left"), "tpr");
  EXPECT_NE(before, after);
  EXPECT_TRUE(wb.acceptSegmentation());  // the segmentation as truth: perfect scores
  EXPECT_TRUE(m.cellText(MetricsPanel::Section::Frame, rowOf(m, "Left"), "tpr").startsWith("100.0 %"))
      << m.cellText(MetricsPanel::Section::Frame, rowOf(m, "Left"), "tpr").toStdString();
}

TEST(StereoWorkbench, TrunkDisparityFromTheMasksAndViewStateRoundTrip) {
  ensureApp();
  StereoWorkbench wb;
  openDemo(wb);
  ASSERT_TRUE(wb.disparityFromMasks());
  EXPECT_NEAR(*wb.annotations()->truth().stereo.leftDisparity, 24, 1);
  wb.imageView(0)->setLayerVisible(StereoImageView::Sky, true);
  wb.setTool(static_cast<int>(StereoImageView::Tool::Eraser));
  const nlohmann::json state = wb.viewState();
  StereoWorkbench other;
  other.restoreViewState(state);
  EXPECT_TRUE(other.imageView(0)->layerVisible(StereoImageView::Sky));
  EXPECT_EQ(other.imageView(1)->tool(), StereoImageView::Tool::Eraser);
  other.restoreViewState({{"layers", "nonsense"}, {"tool", 99}});  // ignored or clamped, no crash
}

// A pair with a calibration is shown rectified; View > "as read" shows the
// images before rectification (without the layers, which are in rectified
// pixels).
TEST(StereoWorkbench, ShowsTheRectifiedAndTheRawImages) {
  ensureApp();
  StereoWorkbench wb;
  LoadedFrame f = wb.demoFrame();
  auto in = std::make_shared<orchard::stereo::StereoInput>(
      *std::any_cast<std::shared_ptr<const orchard::stereo::StereoInput>>(f.input));
  cv::Mat flipped;
  cv::flip(in->left, flipped, 0);  // "as read" differs from what is matched (a new buffer: left shares leftRaw's)
  in->leftRaw = flipped;
  in->rectified = true;
  f.input = std::shared_ptr<const orchard::stereo::StereoInput>(in);
  QSignalSpy done(&wb.runner(), &StereoRunner::finished);
  wb.setFrame(f);
  ASSERT_TRUE(done.wait(60000));
  StereoImageView& v = *wb.imageView(0);
  for (int l = 0; l < StereoImageView::LayerCount; ++l) v.setLayerVisible(static_cast<StereoImageView::Layer>(l), false);
  const QImage rectified = v.composed();
  v.setShowRaw(true);
  const QImage raw = v.composed();
  EXPECT_EQ(raw.pixel(10, 5), toQImage(in->leftRaw).pixel(10, 5));
  EXPECT_NE(raw, rectified);
  v.setShowRaw(false);
  EXPECT_EQ(v.composed(), rectified);
}
