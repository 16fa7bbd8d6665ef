// CloudView rendering through the Qt6/VTK bridge, under Xvfb with Mesa (run by
// ctest through xvfb-run). A synthetic orchard goes through the trunk
// pipeline and the grabbed images must show it: not blank, colour modes that
// differ, detections drawn in their colours, highlight and picking by click.
#include <gtest/gtest.h>

#include <QApplication>
#include <QMouseEvent>
#include <QSignalSpy>
#include <QTest>
#include <algorithm>
#include <cmath>
#include <iostream>
#include <memory>
#include <set>

#include "common/cloud_view.h"
#include "trunks/trunk_cloud.h"
#include "synth/orchard_scene.h"
#include "trunks/trunk_pipeline.h"
#include "common/vtk_gl_widget.h"

using namespace orchard;
using orchard::gui::CloudView;

namespace {

struct Scene {
  trunks::TrunkFrame frame;
  FrameTruth truth;
};

// One small frame for every test: 640x360 keeps the pipeline under a second.
const Scene& scene() {
  static const Scene s = [] {
    OrchardSceneOptions o;
    o.layout = orchardLayout("plum-winter");
    o.seed = 3;
    o.camera.width = 640;
    o.camera.height = 360;
    SyntheticFrame f = renderOrchard(o);
    Scene out;
    out.truth = f.truth;
    out.frame.setCloud(std::make_shared<PointCloud>(std::move(f.cloud)));
    trunks::trunkPipeline().run(trunks::trunkPipeline().defaultParams(), out.frame);
    return out;
  }();
  return s;
}

// The background colour CloudView clears to (0.09, 0.10, 0.12).
bool isBackground(QRgb c) {
  return std::abs(qRed(c) - 23) + std::abs(qGreen(c) - 26) + std::abs(qBlue(c) - 31) < 12;
}

struct ImageStats {
  double foreground = 0;  // fraction of non-background pixels
  std::size_t colours = 0;
};

ImageStats stats(const QImage& image) {
  const QImage img = image.convertToFormat(QImage::Format_RGB32);
  ImageStats s;
  std::set<QRgb> colours;
  std::size_t fg = 0;
  for (int y = 0; y < img.height(); ++y)
    for (int x = 0; x < img.width(); ++x) {
      const QRgb c = img.pixel(x, y);
      if (!isBackground(c)) ++fg;
      colours.insert(c & 0xF8F8F8u);  // 5 bits per channel: ignore dithering noise
    }
  s.foreground = static_cast<double>(fg) / (static_cast<double>(img.width()) * img.height());
  s.colours = colours.size();
  return s;
}

double differingFraction(const QImage& a, const QImage& b) {
  const QImage x = a.convertToFormat(QImage::Format_RGB32), y = b.convertToFormat(QImage::Format_RGB32);
  if (x.size() != y.size()) return 1;
  std::size_t diff = 0;
  for (int r = 0; r < x.height(); ++r)
    for (int c = 0; c < x.width(); ++c) {
      const QRgb p = x.pixel(c, r), q = y.pixel(c, r);
      diff += std::abs(qRed(p) - qRed(q)) + std::abs(qGreen(p) - qGreen(q)) + std::abs(qBlue(p) - qBlue(q)) > 30;
    }
  return static_cast<double>(diff) / (static_cast<double>(x.width()) * x.height());
}

// Pixels of a colour class, with their centroid.
template <class Pred>
std::size_t countPixels(const QImage& image, Pred pred, QPoint* centroid = nullptr) {
  const QImage img = image.convertToFormat(QImage::Format_RGB32);
  std::size_t n = 0;
  double sx = 0, sy = 0;
  for (int y = 0; y < img.height(); ++y)
    for (int x = 0; x < img.width(); ++x)
      if (pred(img.pixel(x, y))) {
        ++n;
        sx += x;
        sy += y;
      }
  if (centroid && n) *centroid = QPoint(static_cast<int>(sx / n), static_cast<int>(sy / n));
  return n;
}

bool greenish(QRgb c) { return qGreen(c) > 120 && qGreen(c) > qRed(c) + 50 && qGreen(c) > qBlue(c) + 40; }
// The highlight (255, 217, 26); the stage colours' brown (205, 150, 80) is not.
bool yellowish(QRgb c) { return qRed(c) > 200 && qGreen(c) > 165 && qBlue(c) < 90; }

// A shown view, exposed and painted once.
std::unique_ptr<CloudView> shownView() {
  auto view = std::make_unique<CloudView>();
  view->resize(640, 480);
  view->show();
  EXPECT_TRUE(QTest::qWaitForWindowExposed(view.get()));
  return view;
}

// Only the stage-3 points (within T_p of the ground), as the polar images
// see the scene: from above, canopies would hide the cylinders under them.
void showNearGround(CloudView& view) {
  const auto& frame = scene().frame;
  PointCloud nearGround;
  for (std::uint32_t i : frame.ground.indices) nearGround.points.push_back(frame.cloud->points[i]);
  nearGround.setUnorganized();
  view.setCloud(nearGround, frame.groundFromInput);
}

}  // namespace

TEST(RenderCloudView, PipelineFindsTrunksInTheTestScene) {
  const auto& dets = scene().frame.selection.detections;
  ASSERT_FALSE(dets.empty());
  EXPECT_GT(std::count_if(dets.begin(), dets.end(), [](const auto& d) { return d.accepted; }), 0);
  EXPECT_FALSE(scene().frame.ground.indices.empty());
}

TEST(RenderCloudView, RendersTheCloudNotABlankImage) {
  auto view = shownView();
  showTrunkFrame(*view, scene().frame);
  view->setGroundTruth(scene().truth);
  ASSERT_FALSE(view->isPlaceholder()) << view->placeholderText().toStdString();
  const QImage img = view->grabImage();
  ASSERT_FALSE(img.isNull());
  EXPECT_EQ(img.size(), QSize(640, 480));
  const ImageStats s = stats(img);
  std::cout << "foreground " << s.foreground << ", colours " << s.colours << "\n";
  EXPECT_GT(s.foreground, 0.3) << "the sensor's view of its own cloud fills most of the image";
  EXPECT_GT(s.colours, 100u);
  img.save("render_cloud_view_sensor.png");
}

TEST(RenderCloudView, HeightAndStageColouringsDiffer) {
  auto view = shownView();
  showTrunkFrame(*view, scene().frame);
  view->setColorMode(CloudView::ColorMode::Height);
  const QImage byHeight = view->grabImage();
  view->setColorMode(CloudView::ColorMode::Stage);
  const QImage byStage = view->grabImage();
  EXPECT_GT(stats(byStage).foreground, 0.3);
  EXPECT_GT(differingFraction(byHeight, byStage), 0.2);
  // Rgb: the cloud's own colours, or height for a cloud without any.
  view->setColorMode(CloudView::ColorMode::Rgb);
  const QImage byRgb = view->grabImage();
  ASSERT_TRUE(view->cloudHasRgb());
  EXPECT_GT(differingFraction(byHeight, byRgb), 0.2);
  PointCloud grey = *scene().frame.cloud;
  grey.rgb.clear();
  const auto& ground = scene().frame.ground.indices;
  view->setCloud(grey, scene().frame.groundFromInput, std::vector<std::uint32_t>(ground.begin(), ground.end()));
  EXPECT_FALSE(view->cloudHasRgb());
  EXPECT_LT(differingFraction(byHeight, view->grabImage()), 0.01);
  byStage.save("render_cloud_view_stage.png");
}

TEST(RenderCloudView, CameraPresetsShowDifferentViews) {
  auto view = shownView();
  showTrunkFrame(*view, scene().frame);
  const QImage sensor = view->grabImage();
  view->setCameraPreset(CloudView::CameraPreset::Top);
  const QImage top = view->grabImage();
  view->setCameraPreset(CloudView::CameraPreset::Side);
  const QImage side = view->grabImage();
  EXPECT_GT(stats(top).foreground, 0.05);
  EXPECT_GT(stats(side).foreground, 0.02);
  EXPECT_GT(differingFraction(sensor, top), 0.2);
  EXPECT_GT(differingFraction(top, side), 0.05);
  top.save("render_cloud_view_top.png");
}

TEST(RenderCloudView, PointSizeChangesCoverage) {
  auto view = shownView();
  showTrunkFrame(*view, scene().frame);
  view->setCameraPreset(CloudView::CameraPreset::Top);
  view->setPointSize(1);
  const double thin = stats(view->grabImage()).foreground;
  view->setPointSize(5);
  const double thick = stats(view->grabImage()).foreground;
  EXPECT_GT(thick, thin * 1.3);
}

TEST(RenderCloudView, DetectionsHighlightAndPickByClick) {
  auto view = shownView();
  const auto& frame = scene().frame;
  showNearGround(*view);
  view->setDetections(orchard::gui::trunkMarks(frame.selection.detections));
  // Stage colours (brown, grey) contain neither green nor yellow.
  view->setColorMode(CloudView::ColorMode::Stage);
  view->setCameraPreset(CloudView::CameraPreset::Top);
  const auto& dets = view->detections();
  const int first = static_cast<int>(std::find_if(dets.begin(), dets.end(), [](const auto& d) { return d.accepted; }) -
                                     dets.begin());
  ASSERT_LT(first, static_cast<int>(dets.size()));

  const QImage plain = view->grabImage();
  plain.save("render_cloud_view_detections.png");
  EXPECT_GT(countPixels(plain, greenish), 20u) << "accepted detections are green cylinders";
  EXPECT_EQ(countPixels(plain, yellowish), 0u);

  view->highlight(first);
  EXPECT_EQ(view->highlighted(), first);
  QPoint centre;
  const QImage lit = view->grabImage();
  ASSERT_GT(countPixels(lit, yellowish, &centre), 5u) << "the highlighted cylinder is yellow";
  lit.save("render_cloud_view_highlight.png");
  EXPECT_EQ(view->detectionAt(centre), first);

  // Clear the highlight, then click on the cylinder: the view picks it.
  view->highlight(-1);
  EXPECT_EQ(countPixels(view->grabImage(), yellowish), 0u);
  auto* gl = view->findChild<gui::VtkGlWidget*>();
  ASSERT_NE(gl, nullptr);
  QSignalSpy picked(view.get(), &CloudView::detectionPicked);
  QTest::mouseClick(gl, Qt::LeftButton, Qt::NoModifier, centre);
  ASSERT_EQ(picked.count(), 1);
  EXPECT_EQ(picked.at(0).at(0).toInt(), first);
  EXPECT_EQ(view->highlighted(), first);

  // A click on empty background picks nothing.
  QTest::mouseClick(gl, Qt::LeftButton, Qt::NoModifier, QPoint(2, 2));
  EXPECT_EQ(picked.count(), 1);
}

// A threshold change only changes the markers: the cloud's image is reused
// (VtkLayerCache), and what shows is what a full paint draws.
TEST(RenderCloudView, AMarkerChangeReusesTheCloudsImageAndLooksAsAFullPaint) {
  auto view = shownView();
  const auto& frame = scene().frame;
  showNearGround(*view);
  std::vector<gui::CylinderMark> marks = orchard::gui::trunkMarks(frame.selection.detections);
  view->setDetections(marks);
  view->setColorMode(CloudView::ColorMode::Stage);  // brown and grey: no marker colour
  view->setCameraPreset(CloudView::CameraPreset::Top);
  auto* gl = view->findChild<gui::VtkGlWidget*>();
  ASSERT_NE(gl, nullptr);
  const QImage accepted = view->grabImage();
  const auto reddish = [](QRgb c) { return qRed(c) > 170 && qRed(c) > qGreen(c) + 90 && qRed(c) > qBlue(c) + 90; };
  ASSERT_GT(countPixels(accepted, greenish), 20u);
  QApplication::processEvents();
  const int base = gl->layers().basePasses(), reused = gl->layers().reusedPasses();

  // Every detection rejected (T_O raised past them): the cloud is not drawn
  // again, the cylinders turn red.
  for (auto& m : marks) m.accepted = false;
  view->setDetections(marks);
  const QImage rejected = view->grabImage();
  EXPECT_EQ(gl->layers().basePasses(), base) << "the cloud was drawn again for a marker change";
  EXPECT_GT(gl->layers().reusedPasses(), reused);
  EXPECT_EQ(countPixels(rejected, greenish), 0u) << "an old marker stayed in the kept image";
  EXPECT_GT(countPixels(rejected, reddish), 20u);
  EXPECT_GT(differingFraction(accepted, rejected), 0.0);

  // The same scene drawn in full is the same image.
  gl->invalidateBase();
  const QImage full = view->grabImage();
  EXPECT_GT(gl->layers().basePasses(), base);
  EXPECT_EQ(differingFraction(rejected, full), 0.0);
  EXPECT_LT(differingFraction(accepted, full), 0.05) << "the cloud is the same";

  // A camera move, a colour change and a point size draw the cloud again.
  int before = gl->layers().basePasses();
  view->setCameraPreset(CloudView::CameraPreset::Side);
  view->grabImage();
  EXPECT_GT(gl->layers().basePasses(), before);
  before = gl->layers().basePasses();
  view->setColorMode(CloudView::ColorMode::Height);
  view->grabImage();
  EXPECT_GT(gl->layers().basePasses(), before);
  before = gl->layers().basePasses();
  view->setPointSize(4);
  view->grabImage();
  EXPECT_GT(gl->layers().basePasses(), before);
}

TEST(RenderCloudView, MouseDragRotatesTheCamera) {
  auto view = shownView();
  showTrunkFrame(*view, scene().frame);
  view->setCameraPreset(CloudView::CameraPreset::Top);
  const QImage before = view->grabImage();
  auto* gl = view->findChild<gui::VtkGlWidget*>();
  ASSERT_NE(gl, nullptr);
  QTest::mousePress(gl, Qt::LeftButton, Qt::NoModifier, QPoint(320, 240));
  // Moves sent directly: QTest::mouseMove may warp the X pointer instead,
  // which carries no button state.
  for (int i = 1; i <= 10; ++i) {
    const QPointF pos(320 + 12 * i, 240 + 6 * i);
    QMouseEvent move(QEvent::MouseMove, pos, gl->mapToGlobal(pos), Qt::NoButton, Qt::LeftButton, Qt::NoModifier);
    QApplication::sendEvent(gl, &move);
  }
  QTest::mouseRelease(gl, Qt::LeftButton, Qt::NoModifier, QPoint(440, 300));
  EXPECT_GT(differingFraction(before, view->grabImage()), 0.05) << "Qt mouse events reach VTK's trackball";
}

TEST(RenderCloudView, NewFramesAndClearDoNotCrash) {
  auto view = shownView();
  for (int i = 0; i < 3; ++i) {
    showTrunkFrame(*view, scene().frame);
    view->setGroundTruth(scene().truth);
    view->highlight(0);
    QApplication::processEvents();
  }
  view->clear();
  EXPECT_EQ(view->pointCount(), 0u);
  EXPECT_EQ(view->highlighted(), -1);
  EXPECT_LT(stats(view->grabImage()).foreground, 0.01);
}

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  QApplication app(argc, argv);
  return RUN_ALL_TESTS();
}
