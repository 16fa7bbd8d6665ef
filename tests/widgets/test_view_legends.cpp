// Every image view says what it shows: a title naming the image, a legend
// of the visible layers in the colours they are drawn with, and a scale. The
// polar view's legend is tested with it (trunks/test_polar_view.cpp); these
// are the stereo, apple and convex views, on their workbenches' demo frames.
#include <gtest/gtest.h>

#include <optional>

#include "widgets/test_app.h"

#include <QSignalSpy>
#include <QTest>

#include "apples/apple_image_view.h"
#include "apples/apple_workbench.h"
#include "common/view_legend.h"
#include "convex/convex_image_view.h"
#include "convex/convex_workbench.h"
#include "stereo/stereo_image_view.h"
#include "stereo/stereo_workbench.h"

using namespace orchard::gui;
using orchard::gui::testing::ensureApp;

namespace {

// By value: the legends are temporaries (ASan caught a pointer into one).
std::optional<LegendEntry> entry(const ViewLegend& l, const QString& text) {
  for (const auto& e : l.entries)
    if (e.text == text) return e;
  return std::nullopt;
}

// Pixels of exactly `colour` in the view's bottom-left quarter, where the
// legend is drawn: a filled swatch leaves a square of them on screen.
int swatchPixels(QWidget* view, QColor colour) {
  const QImage shot = view->grab().toImage().convertToFormat(QImage::Format_RGB32);
  int n = 0;
  for (int y = shot.height() / 2; y < shot.height(); ++y)
    for (int x = 0; x < shot.width() / 2; ++x) n += QColor(shot.pixel(x, y)).rgb() == colour.rgb();
  return n;
}

}  // namespace

TEST(ViewLegends, TheStereoViewNamesItsImageAndTheVisibleStages) {
  ensureApp();
  StereoWorkbench wb;
  QSignalSpy done(&wb.runner(), &StereoRunner::finished);
  wb.setFrame(wb.demoFrame());
  ASSERT_TRUE(done.wait(60000));
  StereoImageView* left = wb.imageView(0);
  left->resize(800, 500);
  ViewLegend l = left->legend();
  EXPECT_TRUE(l.title.startsWith("Left image")) << l.title.toStdString();
  EXPECT_TRUE(wb.imageView(1)->legend().title.startsWith("Right image"));
  const std::optional<LegendEntry> mask = entry(l, "trunk mask");
  ASSERT_TRUE(mask);
  EXPECT_EQ(mask->colour, StereoImageView::layerColour(StereoImageView::Mask));
  EXPECT_GE(swatchPixels(left, mask->colour), 25) << "the mask's swatch is on screen";
  EXPECT_FALSE(entry(l, "sky test discards")) << "a hidden layer is not listed";
  left->setLayerVisible(StereoImageView::Sky, true);
  EXPECT_TRUE(entry(left->legend(), "sky test discards"));
  left->setLayerVisible(StereoImageView::Mask, false);
  EXPECT_FALSE(entry(left->legend(), "trunk mask"));
  left->setShowSegmented(true);
  EXPECT_TRUE(left->legend().title.startsWith("I_s")) << left->legend().title.toStdString();
  // The scale: screen pixels per image pixel at the view's size.
  l = left->legend();
  ASSERT_EQ(l.scales.size(), 1u);
  EXPECT_GT(l.scales[0].pixelsPerUnit, 0);
  EXPECT_NEAR(left->widgetAt({100, 0}).x() - left->widgetAt({0, 0}).x(), 100 * l.scales[0].pixelsPerUnit, 1e-6);
}

TEST(ViewLegends, TheAppleViewNamesTheColourImageAndItsLayers) {
  ensureApp();
  AppleWorkbench wb;
  QSignalSpy done(&wb, &PipelineWorkbench::runFinished);
  wb.setFrame(wb.demoFrame());
  ASSERT_TRUE(done.wait(60000));
  AppleImageView* view = wb.imageView();
  view->resize(800, 600);
  view->fitImage();
  ViewLegend l = view->legend();
  EXPECT_TRUE(l.title.startsWith("Colour image")) << l.title.toStdString();
  EXPECT_TRUE(entry(l, "detected apple (sphere)"));
  EXPECT_TRUE(entry(l, "ground truth"));
  EXPECT_TRUE(entry(l, "P_r: kept by the colour filter"));
  EXPECT_FALSE(entry(l, "P_d: kept by the distance filter")) << "off by default";
  view->setLayerVisible(AppleImageView::DistanceKept, true);
  const std::optional<LegendEntry> pd = entry(view->legend(), "P_d: kept by the distance filter");
  ASSERT_TRUE(pd);
  view->setLayerVisible(AppleImageView::ColourKept, false);
  EXPECT_FALSE(entry(view->legend(), "P_r: kept by the colour filter"));
  EXPECT_GE(swatchPixels(view, view->legend().entries.front().colour), 25);
  ASSERT_EQ(l.scales.size(), 1u);
  const double before = view->legend().scales[0].pixelsPerUnit;
  view->zoomBy(2);
  EXPECT_NEAR(view->legend().scales[0].pixelsPerUnit, 2 * before, 1e-9 * before);
}

TEST(ViewLegends, TheConvexViewNamesTheDepthImageTheRejectionsAndTheGrowingStep) {
  ensureApp();
  ConvexWorkbench wb;
  QSignalSpy done(&wb.runner(), &ConvexRunner::finished);
  wb.setFrame(wb.demoFrame());
  ASSERT_TRUE(done.wait(120000));
  ConvexImageView* view = wb.imageView();
  view->resize(800, 600);
  ViewLegend l = view->legend();
  EXPECT_TRUE(l.title.startsWith("Depth image")) << l.title.toStdString();
  const bool rejectedShown = view->layerVisible(ConvexImageView::Rejected);
  EXPECT_EQ(entry(l, "triangle rejected: grazing (depth jump)").has_value(), rejectedShown);
  view->setLayerVisible(ConvexImageView::Rejected, true);
  const std::optional<LegendEntry> grazing = entry(view->legend(), "triangle rejected: grazing (depth jump)");
  ASSERT_TRUE(grazing);
  EXPECT_EQ(grazing->colour, QColor(255, 0, 0));
  EXPECT_GE(swatchPixels(view, grazing->colour), 25);
  EXPECT_TRUE(entry(view->legend(), "fruit outline (labels)")) << "the synthetic scene has exact labels";
  // Stepping the growing says which event is shown, and what refused means.
  view->setStep(0);
  EXPECT_TRUE(view->legend().title.contains("region growing, event 1 of")) << view->legend().title.toStdString();
  EXPECT_TRUE(entry(view->legend(), "refused so far (hull distance over ε)"));
  view->setStep(-1);
  EXPECT_FALSE(view->legend().title.contains("event"));
}
