// CloudView on a platform without OpenGL widgets (ctest sets
// QT_QPA_PLATFORM=offscreen, as headless CI and ssh sessions run): it must not
// create a GL widget, must not crash, and must show the placeholder with the
// frame's counts. Every setter keeps working, so callers need no special case.
#include <gtest/gtest.h>

#include <QApplication>
#include <QLabel>
#include <QTest>
#include <cmath>
#include <memory>

#include "common/cloud_view.h"
#include "trunks/trunk_cloud.h"
#include "synth/orchard_scene.h"
#include "trunks/trunk_pipeline.h"
#include "common/vtk_gl_widget.h"

using namespace orchard;
using orchard::gui::CloudView;

namespace {

trunks::TrunkFrame smallFrame(FrameTruth* truth) {
  OrchardSceneOptions o;
  o.camera.width = 320;
  o.camera.height = 180;
  SyntheticFrame f = renderOrchard(o);
  if (truth) *truth = f.truth;
  trunks::TrunkFrame frame;
  frame.setCloud(std::make_shared<PointCloud>(std::move(f.cloud)));
  trunks::trunkPipeline().run(trunks::trunkPipeline().defaultParams(), frame);
  return frame;
}

}  // namespace

TEST(CloudViewOffscreen, PlatformIsOffscreenAndHasNoGlWidgets) {
  EXPECT_EQ(QGuiApplication::platformName(), QString("offscreen"));
  EXPECT_FALSE(gui::VtkGlWidget::platformSupportsGl());
}

TEST(CloudViewOffscreen, ShowsThePlaceholderWithTheFrameCounts) {
  FrameTruth truth;
  const trunks::TrunkFrame frame = smallFrame(&truth);
  CloudView view;
  view.resize(400, 300);
  showTrunkFrame(view, frame);
  view.setGroundTruth(truth);
  view.show();
  QApplication::processEvents();

  EXPECT_TRUE(view.isPlaceholder());
  EXPECT_EQ(view.findChild<gui::VtkGlWidget*>(), nullptr) << "no GL widget may be created offscreen";
  auto* label = view.findChild<QLabel*>("cloudViewPlaceholder");
  ASSERT_NE(label, nullptr);
  EXPECT_TRUE(label->isVisible());
  EXPECT_EQ(label->text(), view.placeholderText());
  EXPECT_GT(view.pointCount(), 1000u);
  EXPECT_TRUE(view.placeholderText().contains(QString::number(view.pointCount()) + " points"))
      << view.placeholderText().toStdString();
  EXPECT_TRUE(view.placeholderText().contains(QString::number(frame.selection.detections.size()) + " detections"));
  EXPECT_TRUE(view.placeholderText().contains(QString::number(truth.trunks.size()) + " ground-truth"));

  const QImage img = view.grabImage();
  EXPECT_FALSE(img.isNull());
  EXPECT_EQ(img.size(), QSize(400, 300));
}

TEST(CloudViewOffscreen, EverySetterWorksWithoutTheRenderer) {
  const trunks::TrunkFrame frame = smallFrame(nullptr);
  CloudView view;
  view.show();
  showTrunkFrame(view, frame);
  for (auto mode : {CloudView::ColorMode::Stage, CloudView::ColorMode::Rgb, CloudView::ColorMode::Height}) {
    view.setColorMode(mode);
    EXPECT_EQ(view.colorMode(), mode);
  }
  for (auto preset : {CloudView::CameraPreset::Top, CloudView::CameraPreset::Side, CloudView::CameraPreset::Sensor})
    view.setCameraPreset(preset);
  view.setPointSize(4);
  EXPECT_EQ(view.pointSize(), 4);
  if (!frame.selection.detections.empty()) {
    view.highlight(0);
    EXPECT_EQ(view.highlighted(), 0);
  }
  view.highlight(100000);  // out of range: clears
  EXPECT_EQ(view.highlighted(), -1);
  EXPECT_EQ(view.detectionAt(QPoint(10, 10)), -1);
  QTest::mouseClick(&view, Qt::LeftButton);
  view.clear();
  EXPECT_EQ(view.pointCount(), 0u);
  EXPECT_TRUE(view.placeholderText().contains("0 points"));
  QApplication::processEvents();
}

TEST(CloudViewOffscreen, ACloudWithoutPipelineResults) {
  // A raw cloud (no ground plane, no detections), with colours.
  PointCloud cloud;
  for (int i = 0; i < 100; ++i) {
    cloud.points.emplace_back(static_cast<float>(i) * 0.1f, 0.0f, 0.0f);
    cloud.rgb.push_back(0x336699);
  }
  cloud.points.emplace_back(NAN, NAN, NAN);
  cloud.rgb.push_back(0);
  cloud.setUnorganized();
  CloudView view;
  view.setCloud(cloud);
  view.show();
  EXPECT_EQ(view.pointCount(), 100u) << "missing (NaN) points are not drawn";
  EXPECT_TRUE(view.cloudHasRgb());
  EXPECT_TRUE(view.isPlaceholder());
}

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  QApplication app(argc, argv);
  return RUN_ALL_TESTS();
}
