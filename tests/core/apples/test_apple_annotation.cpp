// Annotating an apple from one click: the sphere put behind the clicked
// surface is the true fruit (exact scenes and the synthetic tree), the box is
// its projected disc, and bad input gives no apple instead of a bad one.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "core/apples/apple_scene.h"
#include "apples/apple_annotation.h"
#include "rgbd/rgbd_io.h"
#include "synth/apple_camera.h"

using namespace orchard;
using namespace orchard::apples;
using orchard::testing::renderScene;
using orchard::testing::SceneOptions;
using orchard::testing::SceneSphere;

TEST(AppleAnnotation, ClickOnAnExactSphereGivesItsCentreAndDisc) {
  const SceneSphere s{{0.12, -0.05, 0.9}, 0.035};
  SceneOptions o;
  const auto frame = renderScene({s}, o);
  const Eigen::Vector2d px = frame->intrinsics.project(s.centre);
  const auto a = appleAtPixel(*frame, px.x(), px.y(), 2 * s.radius);
  ASSERT_TRUE(a);
  // mm quantisation and the window's median (the surface curves away from
  // the centre pixel) leave about a millimetre.
  EXPECT_LT((a->centre - s.centre).norm(), 0.002);
  EXPECT_DOUBLE_EQ(a->diameter, 0.07);
  EXPECT_TRUE(a->centreKnown);
  EXPECT_EQ(a->visibility, AppleVisibility::Unknown);
  ASSERT_TRUE(a->box);
  const double r = o.f * s.radius / s.centre.z();
  EXPECT_NEAR(a->box->u1 - a->box->u0, 2 * r, 1.0);
  EXPECT_NEAR(0.5 * (a->box->v0 + a->box->v1), px.y(), 0.5);

  // The organized cloud of the same frame gives the same apple.
  const PointCloud cloud = rgbdToCloud(*frame);
  const auto b = appleAtPixel(cloud, frame->intrinsics, px.x(), px.y(), 2 * s.radius);
  ASSERT_TRUE(b);
  EXPECT_LT((b->centre - a->centre).norm(), 1e-6);
}

TEST(AppleAnnotation, ADiameterOtherThanTheFruitsShiftsTheCentreAlongTheRayOnly) {
  const SceneSphere s{{0.0, 0.0, 1.0}, 0.04};
  const auto frame = renderScene({s}, {});
  const Eigen::Vector2d px = frame->intrinsics.project(s.centre);
  const auto a = appleAtPixel(*frame, px.x(), px.y(), 0.06);
  ASSERT_TRUE(a);
  // Surface at 0.96 m, centre 3 cm behind it: 1 cm in front of the truth.
  EXPECT_NEAR(a->centre.z(), 0.99, 0.002);
  EXPECT_NEAR(a->centre.x(), 0.0, 0.002);
}

TEST(AppleAnnotation, MissingDepthAtTheClickUsesTheWidenedWindow) {
  const SceneSphere s{{0.0, 0.0, 1.0}, 0.04};
  auto frame = renderScene({s}, {});
  const Eigen::Vector2d px = frame->intrinsics.project(s.centre);
  const int u = static_cast<int>(std::lround(px.x())), v = static_cast<int>(std::lround(px.y()));
  frame->depth(cv::Rect(u - 4, v - 4, 9, 9)).setTo(0);  // a dropout hole under the click
  const auto a = appleAtPixel(*frame, px.x(), px.y(), 0.08);
  ASSERT_TRUE(a);
  EXPECT_LT((a->centre - s.centre).norm(), 0.004);
}

TEST(AppleAnnotation, OnTheSyntheticTreeTheClickedCentreIsTheTruth) {
  AppleTreeOptions o;
  o.seed = 1;
  const SyntheticAppleFrame f = renderAppleTree(o);
  int tested = 0;
  for (std::size_t i = 0; i < f.truth.size(); ++i) {
    const AppleTruth& t = f.truth[i];
    if (t.visibility != AppleVisibility::Full) continue;
    const Eigen::Vector2d px = f.frame.intrinsics.project(t.centre);
    const int u = static_cast<int>(std::lround(px.x())), v = static_cast<int>(std::lround(px.y()));
    if (f.labels.at<int>(v, u) != static_cast<int>(i) + 1) continue;
    const auto a = appleAtPixel(f.frame, px.x(), px.y(), t.diameter);
    ASSERT_TRUE(a) << t.id;
    // Time-of-flight noise (1.5 mm at 1 m, squared with range) and leaves
    // at the rim: within a centimetre.
    EXPECT_LT((a->centre - t.centre).norm(), 0.01) << t.id;
    ++tested;
  }
  EXPECT_GE(tested, 5);
}

TEST(AppleAnnotation, BadInputGivesNoApple) {
  const auto frame = renderScene({{{0.0, 0.0, 1.0}, 0.04}}, {});
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(appleAtPixel(*frame, nan, 10, 0.07));
  EXPECT_FALSE(appleAtPixel(*frame, -5, 10, 0.07));
  EXPECT_FALSE(appleAtPixel(*frame, 10, 1e30, 0.07));
  EXPECT_FALSE(appleAtPixel(*frame, 10, 10, 0));
  EXPECT_FALSE(appleAtPixel(*frame, 10, 10, -0.07));
  RgbdFrame empty;
  EXPECT_FALSE(appleAtPixel(empty, 10, 10, 0.07));
  SceneOptions none;
  none.backgroundZ = 0;  // no depth anywhere off the fruit
  const auto dark = renderScene({}, none);
  EXPECT_FALSE(appleAtPixel(*dark, 320, 240, 0.07));
  PointCloud unorganized;
  unorganized.points.assign(10, Eigen::Vector3f(0, 0, 1));
  unorganized.setUnorganized();
  EXPECT_FALSE(appleAtPixel(unorganized, frame->intrinsics, 1, 0, 0.07));
  EXPECT_FALSE(projectedDiscBox({0, 0, -1}, 0.07, frame->intrinsics));
}
