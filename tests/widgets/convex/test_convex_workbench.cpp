// The convex-surface pipeline in the workbench, on a synthetic fruit scene
// written to disk as a user's depth image (NAME_depth.png with its labels and
// intrinsics beside) and opened as the GUI opens files: the overlay has each
// segment's colour where the segment is; stepping the growing to event 0
// shows the seed triangle alone; a click on a fruit and the key 1 add a C1
// FruitMark with the fruit's label box (undo removes it); an epsilon change
// re-runs only the growing and changes the segment count; the tooltip names
// the segment.
#include <gtest/gtest.h>

#include <QFileInfo>
#include <QSignalSpy>
#include <QTemporaryDir>
#include <QTest>
#include <QTextBrowser>
#include <QTimer>
#include <QUndoStack>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "annotation/frame_truth.h"
#include "common/annotation_document.h"
#include "common/cloud_view.h"
#include "common/param_model.h"
#include "common/workbench.h"
#include "convex/convex_frame_set.h"
#include "convex/convex_image_view.h"
#include "convex/convex_input.h"
#include "convex/convex_scenes.h"
#include "convex/convex_workbench.h"
#include "convex/fruit_scenes.h"
#include "registry/pipelines.h"
#include "widgets/test_app.h"

using namespace orchard;
using namespace orchard::gui;
using orchard::gui::testing::ensureApp;
namespace cx = orchard::convex;

namespace {

// A fruit scene as files, opened through the pipeline's interface (as CloudLoader does).
LoadedFrame writeAndOpen(const QTemporaryDir& dir, std::uint64_t seed) {
  const cx::RenderedScene s = cx::renderFruitScene(cx::fruitSceneOptions(seed, false, false));
  const std::string stem = dir.filePath("fruit_depth").toStdString();
  cx::writeRenderedScene(s, stem + ".png", stem + ".labels.png", stem + ".intrinsics.json");
  const PipelineInterface& p = pipelineById("convex");
  LoadedFrame f;
  f.path = QString::fromStdString(stem + ".png");
  f.input = p.openFrame(stem + ".png");
  f.truth = p.truthBeside(stem + ".png", nullptr);
  f.truthPath = QString::fromStdString(sidecarPathFor(stem + ".png"));
  return f;
}

struct Opened {
  QTemporaryDir dir;
  ConvexWorkbench wb;
};

void open(Opened& o) {
  ASSERT_TRUE(o.dir.isValid());
  o.wb.mainView()->resize(1000, 900);
  o.wb.mainView()->show();
  QSignalSpy done(&o.wb.runner(), &ConvexRunner::finished);
  o.wb.setFrame(writeAndOpen(o.dir, 3));
  ASSERT_TRUE(done.wait(120000));
  ASSERT_TRUE(o.wb.lastSnapshot());
  ASSERT_FALSE(o.wb.lastSnapshot()->input->labels.empty()) << "the labels beside the depth were not found";
  ASSERT_GT(o.wb.lastSnapshot()->growing.segments.size(), 1u);
}

// Only the segments drawn: the mesh, the rejected triangles and the outlines would cover pixels.
void segmentsOnly(ConvexImageView& v) {
  v.setLayerVisible(ConvexImageView::Mesh, false);
  v.setLayerVisible(ConvexImageView::Rejected, false);
  v.setLayerVisible(ConvexImageView::Truth, false);
  v.setLayerVisible(ConvexImageView::Marks, false);
}

QColor segmentQColor(int s) {
  const cv::Vec3b c = cx::segmentColour(s);
  return {c[2], c[1], c[0]};
}

int distance(QRgb a, QColor b) {
  return std::abs(qRed(a) - b.red()) + std::abs(qGreen(a) - b.green()) + std::abs(qBlue(a) - b.blue());
}

// The interior pixel of the largest fruit (farthest from its border).
cv::Point fruitInterior(const cx::ObjectLabels& labels, int* idOut) {
  int best = -1, most = 0;
  for (const auto& [id, o] : labels.objects)
    if (o.fruit)
      if (const int n = cv::countNonZero(labels.ids == id); n > most) most = n, best = id;
  cv::Mat dist;
  cv::distanceTransform(labels.ids == best, dist, cv::DIST_L2, 3);
  cv::Point at;
  cv::minMaxLoc(dist, nullptr, nullptr, nullptr, &at);
  *idOut = best;
  return at;
}

}  // namespace

TEST(ConvexWorkbench, IsRegisteredAfterTheOtherPipelines) {
  ensureApp();
  const auto all = makeWorkbenches();
  ASSERT_FALSE(all.empty());
  const auto& convex = all.back();
  EXPECT_EQ(convex->name(), "convex");
  std::size_t specs = 0;
  for (const auto& g : convex->paramGroups()) specs += g.specs.size();
  EXPECT_EQ(specs, convex->model()->params().specs().size());
}

TEST(ConvexWorkbench, TheOverlayHasEachSegmentsColourWhereTheSegmentIs) {
  ensureApp();
  Opened o;
  open(o);
  ConvexImageView& v = *o.wb.imageView();
  segmentsOnly(v);
  const cv::Mat& labels = o.wb.lastSnapshot()->segmentLabels;
  const QImage composed = v.composed(), base = v.base();
  ASSERT_EQ(composed.width(), labels.cols);
  int checked = 0, coloured = 0, untouched = 0, outside = 0;
  for (int y = 0; y < labels.rows; ++y)
    for (int x = 0; x < labels.cols; ++x) {
      const int s = labels.at<int>(y, x);
      if (s < 0) {
        // Outside every segment the picture is the depth image (or a rejected triangle's tint, off here).
        ++outside;
        untouched += composed.pixel(x, y) == base.pixel(x, y);
        continue;
      }
      ++checked;
      const QColor c = segmentQColor(s);
      coloured += distance(composed.pixel(x, y), c) + 30 < distance(base.pixel(x, y), c);
    }
  ASSERT_GT(checked, 1000);
  EXPECT_TRUE(o.wb.cloudView()->hasPointColors()) << "the 3D view colours the points by segment";
  EXPECT_GT(coloured, checked * 95 / 100);
  EXPECT_EQ(untouched, outside);
  // The segments layer off: the depth image alone.
  v.setLayerVisible(ConvexImageView::Segments, false);
  EXPECT_EQ(v.composed(), v.base());
  // The rejected triangles on: grazing ones' pixels turn red, those over holes blue.
  v.setLayerVisible(ConvexImageView::Rejected, true);
  const auto& snap = *o.wb.lastSnapshot();
  const QImage mesh = v.composed();
  int grazing = 0, red = 0, holes = 0, blue = 0;
  for (int y = 0; y < mesh.height(); ++y)
    for (int x = 0; x < mesh.width(); ++x) {
      const int t = snap.triangleAt(x, y);
      if (t < 0 || snap.mesh.kept(t)) continue;
      const QRgb p = mesh.pixel(x, y);
      if (snap.mesh.rejection[static_cast<std::size_t>(t)] == cx::Rejection::Grazing)
        ++grazing, red += qRed(p) > qBlue(p) + 60 && qRed(p) > qGreen(p) + 60;
      else
        ++holes, blue += qBlue(p) > qRed(p) + 60;
    }
  ASSERT_GT(grazing, 50);
  EXPECT_EQ(red, grazing);
  EXPECT_EQ(blue, holes);
}

TEST(ConvexWorkbench, TheColourImageOfAnRgbdFrameIsAToggle) {
  ensureApp();
  Opened o;
  ASSERT_TRUE(o.dir.isValid());
  LoadedFrame f = writeAndOpen(o.dir, 3);
  // A colour image beside the depth by the RGB-D naming rule (STEM_rgb.png for STEM_depth.png).
  const auto depth = std::any_cast<std::shared_ptr<const cx::ConvexInput>>(f.input)->depth;
  ASSERT_TRUE(cv::imwrite(o.dir.filePath("fruit_rgb.png").toStdString(),
                          cv::Mat(depth.z.size(), CV_8UC3, cv::Scalar(200, 120, 20))));
  f.input = pipelineById("convex").openFrame(f.path.toStdString());
  QSignalSpy done(&o.wb.runner(), &ConvexRunner::finished);
  o.wb.setFrame(f);
  ASSERT_TRUE(done.wait(120000));
  ConvexImageView& v = *o.wb.imageView();
  const QRgb depthPixel = v.base().pixel(0, 0);
  v.setShowColor(true);
  EXPECT_EQ(v.base().pixel(0, 0), qRgb(20, 120, 200));
  v.setShowColor(false);
  EXPECT_EQ(v.base().pixel(0, 0), depthPixel);
}

TEST(ConvexWorkbench, SteppingTheTraceToZeroShowsOnlyTheSeed) {
  ensureApp();
  Opened o;
  open(o);
  ConvexImageView& v = *o.wb.imageView();
  segmentsOnly(v);
  const auto& s = *o.wb.lastSnapshot();
  ASSERT_FALSE(s.growing.trace.empty());
  ASSERT_EQ(s.growing.trace[0].kind, cx::GrowEvent::Kind::Seed);
  const int seed = s.growing.trace[0].triangle;
  o.wb.setStep(0);
  EXPECT_EQ(v.step(), 0);
  int grown = 0;
  for (int t : v.stepState().segmentOf) grown += t >= 0;
  EXPECT_EQ(grown, 1);
  EXPECT_EQ(v.stepState().segmentOf[static_cast<std::size_t>(seed)], 0);
  // On the pixels: every changed one belongs to the seed triangle.
  const QImage composed = v.composed(), base = v.base();
  int changed = 0, onSeed = 0;
  for (int y = 0; y < composed.height(); ++y)
    for (int x = 0; x < composed.width(); ++x)
      if (composed.pixel(x, y) != base.pixel(x, y)) ++changed, onSeed += s.triangleAt(x, y) == seed;
  EXPECT_GT(changed, 0);
  EXPECT_EQ(onSeed, changed);
  // Further on, more triangles; "finished" brings back every segment.
  o.wb.setStep(static_cast<int>(s.growing.trace.size()) / 2);
  int later = 0;
  for (int t : v.stepState().segmentOf) later += t >= 0;
  EXPECT_GT(later, 1);
  o.wb.setStep(-1);
  EXPECT_EQ(v.stepState().segments, static_cast<int>(s.growing.segments.size()));
}

TEST(ConvexWorkbench, AClickOnAFruitAndKeyOneAddAnUndoableC1Mark) {
  ensureApp();
  Opened o;
  open(o);
  ConvexImageView& v = *o.wb.imageView();
  int id = 0;
  const cv::Point p = fruitInterior(o.wb.lastSnapshot()->input->labels, &id);
  const int index = o.wb.undoStack()->index();
  QTest::mouseClick(&v, Qt::LeftButton, {}, v.widgetAt({p.x + 0.5, p.y + 0.5}).toPoint());
  ASSERT_TRUE(o.wb.selection());
  QTest::keyClick(&v, Qt::Key_1);
  const FruitMarkList& marks = o.wb.annotations()->truth().convexFruit;
  ASSERT_EQ(marks.size(), 1u);
  EXPECT_EQ(marks[0].category, 1);
  // The box is the fruit's exact label's bounds, not the segment's.
  const cv::Rect r = cv::boundingRect(o.wb.lastSnapshot()->input->labels.ids == id);
  EXPECT_EQ(marks[0].box.u0, r.x);
  EXPECT_EQ(marks[0].box.v1, r.y + r.height - 1);
  EXPECT_EQ(o.wb.undoStack()->index(), index + 1);
  EXPECT_TRUE(o.wb.tablesView()->toPlainText().contains("Chosen by a person"));
  // Another key on the same fruit changes its category, one more step.
  QTest::keyClick(&v, Qt::Key_3);
  ASSERT_EQ(o.wb.annotations()->truth().convexFruit.size(), 1u);
  EXPECT_EQ(o.wb.annotations()->truth().convexFruit[0].category, 3);
  o.wb.undoStack()->undo();
  EXPECT_EQ(o.wb.annotations()->truth().convexFruit[0].category, 1);
  o.wb.undoStack()->undo();
  EXPECT_TRUE(o.wb.annotations()->truth().convexFruit.empty());
  // The edit was autosaved beside the frame while it lasted.
  o.wb.undoStack()->redo();
  EXPECT_TRUE(QFileInfo::exists(o.wb.annotations()->autosavePath()));
}

TEST(ConvexWorkbench, AnEpsilonChangeRerunsTheGrowingAndChangesTheSegmentCount) {
  ensureApp();
  Opened o;
  open(o);
  const std::size_t before = o.wb.lastSnapshot()->growing.segments.size();
  QSignalSpy done(&o.wb.runner(), &ConvexRunner::finished);
  ASSERT_TRUE(o.wb.model()->set("epsilon", 40));
  ASSERT_TRUE(done.wait(120000));
  const auto& s = *o.wb.lastSnapshot();
  EXPECT_LT(s.growing.segments.size(), before) << "a looser convexity threshold merges segments";
  EXPECT_EQ(s.report.stages[static_cast<std::size_t>(s.report.firstRecomputed)].id, "grow");
  // The step range follows the new trace.
  o.wb.setStep(1 << 30);
  EXPECT_EQ(o.wb.imageView()->step(), static_cast<int>(s.growing.trace.size()) - 1);
}

// A working range short of all the depth (the paper's 0.6 m on real data)
// says so under the image instead of showing an empty picture.
TEST(ConvexWorkbench, AWorkingRangeShortOfTheDepthSaysSo) {
  ensureApp();
  Opened o;
  open(o);
  ASSERT_TRUE(o.wb.model()->set("max_range", 0.2));
  ASSERT_TRUE(QTest::qWaitFor([&] { return o.wb.lastSnapshot()->growing.segments.empty(); }, 120000));
  EXPECT_TRUE(o.wb.stepDescription().contains("raise max_range")) << o.wb.stepDescription().toStdString();
  ASSERT_TRUE(o.wb.model()->set("max_range", 0.6));
  ASSERT_TRUE(QTest::qWaitFor([&] { return !o.wb.lastSnapshot()->growing.segments.empty(); }, 120000));
  EXPECT_FALSE(o.wb.stepDescription().contains("Warning")) << o.wb.stepDescription().toStdString();
}

TEST(ConvexWorkbench, TheTooltipDescribesTheSegmentAndTheTriangle) {
  ensureApp();
  Opened o;
  open(o);
  const cv::Mat& labels = o.wb.lastSnapshot()->segmentLabels;
  std::vector<cv::Point> on;
  cv::findNonZero(labels >= 0, on);
  ASSERT_FALSE(on.empty());
  const cv::Point p = on[on.size() / 2];
  const QString text = o.wb.hoverText({p.x + 0.5, p.y + 0.5});
  EXPECT_TRUE(text.contains(QString("Segment %1:").arg(labels.at<int>(p))));
  EXPECT_TRUE(text.contains("cm²"));
  EXPECT_TRUE(text.contains("hull distance"));
  EXPECT_TRUE(text.contains("Triangle"));
  EXPECT_TRUE(text.contains("kept"));
  // While stepping, the tooltip tells what the growing did to the triangle:
  // a refusal with its hull distance, at a refused triangle that owns pixels.
  const auto& snap = *o.wb.lastSnapshot();
  int refusal = -1;
  cv::Point at;
  for (std::size_t i = 0; i < snap.growing.trace.size() && refusal < 0; ++i) {
    if (snap.growing.trace[i].kind != cx::GrowEvent::Kind::Refused) continue;
    std::vector<cv::Point> owned;
    cv::findNonZero(snap.triangleIndex == snap.growing.trace[i].triangle, owned);
    if (!owned.empty()) refusal = static_cast<int>(i), at = owned.front();
  }
  ASSERT_GE(refusal, 0);
  o.wb.setStep(refusal);
  const QString stepped = o.wb.hoverText({at.x + 0.5, at.y + 0.5});
  EXPECT_TRUE(stepped.contains(QString("Event %1 of").arg(refusal))) << stepped.toStdString();
  EXPECT_TRUE(stepped.contains("refused by segment")) << stepped.toStdString();
  EXPECT_TRUE(stepped.contains("hull distance")) << stepped.toStdString();
  o.wb.setStep(-1);
  EXPECT_FALSE(o.wb.hoverText({at.x + 0.5, at.y + 0.5}).contains("Event "));
  // Table I of the frame is there (computed categories from the labels).
  EXPECT_TRUE(o.wb.tablesView()->toPlainText().contains("C1"));
}

TEST(ConvexWorkbench, TableIOfTheSetFollowsTheFrameList) {
  ensureApp();
  Opened o;
  open(o);
  QTemporaryDir other;
  ASSERT_TRUE(other.isValid());
  const LoadedFrame second = writeAndOpen(other, 5);
  o.wb.setFrames({o.dir.filePath("fruit_depth.png"), second.path});
  for (int i = 0; i < 600 && !o.wb.tablesView()->toPlainText().contains("Whole set"); ++i) QTest::qWait(100);
  EXPECT_TRUE(o.wb.tablesView()->toPlainText().contains("Whole set (2 of 2 images annotated)"));
}

TEST(ConvexWorkbench, TheViewStateRoundTripsThroughASession) {
  ensureApp();
  ConvexWorkbench a, b;
  a.imageView()->setLayerVisible(ConvexImageView::Mesh, false);
  a.imageView()->setLayerVisible(ConvexImageView::Truth, false);
  const nlohmann::json state = a.viewState();
  b.restoreViewState(state);
  EXPECT_FALSE(b.imageView()->layerVisible(ConvexImageView::Mesh));
  EXPECT_FALSE(b.imageView()->layerVisible(ConvexImageView::Truth));
  EXPECT_TRUE(b.imageView()->layerVisible(ConvexImageView::Segments));
  EXPECT_EQ(b.viewState(), state);
  b.restoreViewState(nlohmann::json::array());  // not a state: ignored
  EXPECT_EQ(b.viewState(), state);
}

// The replay (play button, and each demo-mode frame) takes the same number
// of frames whatever the trace's length: a talk-sized kGrowingSeconds.
TEST(ConvexWorkbench, TheGrowingReplaysInAFixedNumberOfFramesThenShowsTheResult) {
  ensureApp();
  Opened o;
  open(o);
  ConvexWorkbench& wb = o.wb;
  const int n = wb.traceLength();
  ASSERT_GT(n, 1000);
  auto* timer = wb.findChild<QTimer*>("growTimer");
  ASSERT_NE(timer, nullptr);
  wb.demoTick();
  EXPECT_TRUE(wb.growingPlays());
  EXPECT_EQ(wb.step(), 0);
  int frames = 0, last = -1;
  while (wb.growingPlays() && frames < 10000) {
    QMetaObject::invokeMethod(timer, "timeout", Qt::DirectConnection);
    ++frames;
    if (wb.growingPlays()) {
      EXPECT_GT(wb.step(), last) << "always forward";
      last = wb.step();
    }
  }
  const int budget = ConvexWorkbench::kGrowingSeconds * 1000 / ConvexWorkbench::kGrowingFrameMs;
  EXPECT_LE(frames, budget + 1);
  EXPECT_GE(frames, budget * 9 / 10);
  EXPECT_EQ(wb.step(), -1) << "ends on the finished segments";
  wb.playGrowing();
  wb.setDemoMode(false);  // leaving demo mode stops it
  EXPECT_FALSE(wb.growingPlays());
}
