// Stage 7: an apple's diameter from its outline in the colour image at its
// depth (apple_silhouette.h). The frames are ray-cast exactly; the apple's
// points are only its central cap, as stage 3 delivers them on a real
// time-of-flight camera, and its sphere is wrong, as stage 5's then is.
#include <gtest/gtest.h>

#include <cmath>

#include "apple_scene.h"
#include "apples/apple_pipeline.h"
#include "apples/apple_silhouette.h"
#include "rgbd/rgbd_io.h"

using namespace orchard;
using namespace orchard::apples;
using namespace orchard::testing;

namespace {

const Eigen::Vector3d kCentre(0.02, -0.01, 1.0);
const double kRadius = 0.038;  // a 76 mm apple

struct Scene {
  std::shared_ptr<RgbdFrame> frame;
  PointCloud cloud;
};

// A leaf in front (green, 0.9 m) over the pixel rectangle, and the plane behind
// painted brown, as soil and bark are: brown passes the red colour rule.
Scene render(const std::vector<SceneSphere>& spheres, cv::Rect leaf = {}, bool brownBehind = true) {
  SceneOptions o;
  o.backgroundZ = 1.5;
  Scene s;
  s.frame = renderScene(spheres, o);
  for (int v = 0; v < o.height; ++v)
    for (int u = 0; u < o.width; ++u) {
      if (leaf.contains({u, v})) {
        s.frame->color.at<cv::Vec3b>(v, u) = {40, 150, 50};
        s.frame->depth.at<std::uint16_t>(v, u) = 900;
      } else if (brownBehind && s.frame->depth.at<std::uint16_t>(v, u) == 1500) {
        s.frame->color.at<cv::Vec3b>(v, u) = {40, 60, 120};
      }
    }
  s.cloud = rgbdToCloud(*s.frame);
  return s;
}

// The apple as stage 6 leaves it: the points within `capDeg` of the view
// axis (seen from the sphere's centre), a sphere of `sphereRadius`.
Apple capApple(const Scene& s, double sphereRadius, double capDeg = 35) {
  Apple a;
  a.centre = kCentre;
  a.diameter = a.sphereDiameter = 2 * sphereRadius;
  const double cosMax = std::cos(capDeg * M_PI / 180);
  for (std::uint32_t i = 0; i < s.cloud.size(); ++i) {
    const Eigen::Vector3d p = s.cloud.points[i].cast<double>();
    if (!p.allFinite() || std::fabs((p - kCentre).norm() - kRadius) > 0.002) continue;
    if ((p - kCentre).normalized().dot(-kCentre.normalized()) >= cosMax) a.indices.push_back(i);
  }
  return a;
}

double measured(const Scene& s, Apple a, const SilhouetteParams& p = {}) {
  std::vector<Apple> apples{std::move(a)};
  measureDiameters(apples, s.cloud, s.frame.get(), &s.frame->intrinsics, ColorFilterParams{}, p);
  return apples[0].diameter;
}

}  // namespace

TEST(AppleSilhouette, RadiusFromSilhouetteInvertsTheProjection) {
  // The silhouette of a sphere of radius R at centre depth z_c has radius
  // f R / sqrt(z_c^2 - R^2) on the image; z_f = z_c - R is its front.
  for (double R : {0.025, 0.038, 0.05})
    for (double zc : {0.6, 1.4, 2.0}) {
      const double f = 1040, rPx = f * R / std::sqrt(zc * zc - R * R);
      EXPECT_NEAR(radiusFromSilhouette(rPx, zc - R, f), R, 1e-9);
    }
}

TEST(AppleSilhouette, WholeFruitFromItsCapAndAWrongSphere) {
  const Scene s = render({{kCentre, kRadius}});
  Apple a = capApple(s, 0.027);  // the sphere says 54 mm
  ASSERT_GT(a.indices.size(), 300u);
  std::vector<Apple> apples{a};
  measureDiameters(apples, s.cloud, s.frame.get(), &s.frame->intrinsics, ColorFilterParams{}, SilhouetteParams{});
  const SilhouetteCircle& c = apples[0].silhouette;
  ASSERT_TRUE(c.valid);
  EXPECT_FALSE(c.sphereKept);
  EXPECT_NEAR(apples[0].diameter, 2 * kRadius, 0.003);
  EXPECT_EQ(apples[0].sphereDiameter, 0.054);
  const Eigen::Vector2d uv = s.frame->intrinsics.project(kCentre);
  EXPECT_NEAR(c.u, uv.x(), 1.0);
  EXPECT_NEAR(c.v, uv.y(), 1.0);
  EXPECT_NEAR(c.frontDepth, kCentre.z() - kRadius, 0.002);
}

TEST(AppleSilhouette, LeafInFrontAndTouchingNeighbourStayOffTheCircle) {
  const Eigen::Vector2d uv = SceneOptions{}.f * Eigen::Vector2d(kCentre.x(), kCentre.y()) / kCentre.z() +
                             Eigen::Vector2d(319.5, 239.5);
  const int rPx = static_cast<int>(SceneOptions{}.f * kRadius / kCentre.z());
  // A leaf over the left third of the fruit.
  const cv::Rect leaf(static_cast<int>(uv.x()) - rPx - 5, static_cast<int>(uv.y()) - rPx - 5, rPx * 2 / 3 + 5, 2 * rPx + 10);
  const Scene withLeaf = render({{kCentre, kRadius}}, leaf);
  EXPECT_NEAR(measured(withLeaf, capApple(withLeaf, 0.027)), 2 * kRadius, 0.003);
  // A second apple touching on the right, at the same depth: one colour region.
  const Eigen::Vector3d right = kCentre + Eigen::Vector3d(2 * kRadius + 0.0005, 0.004, 0);
  const Scene pair = render({{kCentre, kRadius}, {right, 0.036}});
  EXPECT_NEAR(measured(pair, capApple(pair, 0.027)), 2 * kRadius, 0.003);
  // Without the depth behind the fruit, the brown plane would join the fruit's
  // colour region: the region's outline is then the search disc's edge, which
  // is left out, and the fruit's own edge is still what the circle finds.
  EXPECT_NEAR(measured(render({{kCentre, kRadius}}, {}, false), capApple(render({{kCentre, kRadius}}, {}, false), 0.027)),
              2 * kRadius, 0.003);
}

TEST(AppleSilhouette, AnAgreeingSphereAndThePaperReadingKeepTheSphere) {
  const Scene s = render({{kCentre, kRadius}});
  // The right sphere explains the outline as well as the best circle: kept.
  std::vector<Apple> apples{capApple(s, kRadius)};
  measureDiameters(apples, s.cloud, s.frame.get(), &s.frame->intrinsics, ColorFilterParams{}, SilhouetteParams{});
  ASSERT_TRUE(apples[0].silhouette.valid);
  EXPECT_TRUE(apples[0].silhouette.sphereKept);
  EXPECT_EQ(apples[0].diameter, 2 * kRadius);
  // diameter_from = sphere (the paper): the wrong sphere stands.
  SilhouetteParams paper;
  paper.source = DiameterSource::Sphere;
  EXPECT_EQ(measured(s, capApple(s, 0.027), paper), 0.054);
  // No colour (an unorganized cloud without an image): the sphere.
  PointCloud grey = s.cloud;
  grey.rgb.clear();
  std::vector<Apple> noColour{capApple(s, 0.027)};
  measureDiameters(noColour, grey, nullptr, &s.frame->intrinsics, ColorFilterParams{}, SilhouetteParams{});
  EXPECT_EQ(noColour[0].diameter, 0.054);
  EXPECT_FALSE(noColour[0].silhouette.valid);
  // Too small a fruit range for the outline: no circle, the sphere.
  SilhouetteParams tiny;
  tiny.fruitMin = 0.01, tiny.fruitMax = 0.02;
  EXPECT_EQ(measured(s, capApple(s, 0.027), tiny), 0.054);
}

TEST(AppleSilhouette, StageSevenReRunsAloneFromTheSpheres) {
  SceneOptions o;
  o.depthNoise = 0.001;
  AppleFrame f;
  f.setRgbd(renderScene({{kCentre, kRadius}, {kCentre + Eigen::Vector3d(-0.12, 0.05, 0.1), 0.033}}, o));
  ParamSet params = applePipeline().defaultParams();
  applePipeline().run(params, f);
  ASSERT_EQ(f.apples.size(), 2u);
  const auto first = f.apples;
  params.set("silhouette_band", 2.5);
  RunReport r = applePipeline().run(params, f);
  EXPECT_EQ(r.firstRecomputed, 6);
  params.set("silhouette_band", applePipeline().defaultParams().real("silhouette_band"));
  applePipeline().run(params, f);
  for (std::size_t i = 0; i < first.size(); ++i) {
    EXPECT_EQ(f.apples[i].diameter, first[i].diameter);
    EXPECT_EQ(f.apples[i].sphereDiameter, first[i].sphereDiameter);
  }
  params.setText("diameter_from", "sphere");
  applePipeline().run(params, f);
  for (const auto& a : f.apples) EXPECT_EQ(a.diameter, a.sphereDiameter);
}
