#pragma once
// Stage 7 (not in the paper): each apple's diameter from its silhouette in the
// colour image, scaled by its depth.
//
// Why: on a real time-of-flight camera the sphere of stage 5 scatters. On the
// GRAP Azure Kinect frames it is -2.3 +- 14.9 mm against the caliper (the
// paper reports 5-8 mm). The reason is that the fit sees a cap, not a sphere:
//   * the 3 mm Euclidean chain of stage 3 breaks where the fruit's surface
//     turns away from the camera (neighbouring pixels there differ in depth by
//     more than d_th), so a cluster holds about 70-75 % of the fruit's mask;
//   * on a cap of that angular extent, the radius trades off against the
//     centre's depth, and 1-2 mm of depth noise moves the radius by
//     centimetres.
// The fruit's outline in the colour image is sharp and does not depend on the
// depth at its rim. Its radius in pixels, r_px, and the depth of the fruit's
// front z_f give the radius R of a sphere whose silhouette that is:
//   r_px = f R / sqrt(z_c^2 - R^2),  z_c = z_f + R.
//
// How, per apple:
//   1. the stage-2 colour rule is applied to every pixel of a disc around
//      the apple's pixels (radius 1.3 x fruit_max / 2 at z_f), with or
//      without depth, less the pixels whose depth lies beyond the back of the
//      largest fruit (z_f + fruit_max): brown soil and bark pass a red rule;
//   2. of that colour mask (3x3 opening) the connected region holding most of
//      the apple's own pixels is the fruit (5x5 closing);
//   3. its outline, less the points the search disc or the image border cut;
//   4. a RANSAC circle on the outline, radius within fruit_min .. fruit_max
//      at z_f, inlier band `silhouette_band` px, refitted by least squares on
//      its inliers. The outline beside a leaf or a neighbouring fruit is not
//      on the circle; the fruit's own free arc is, so the consensus finds it.
//      A circle whose inside shows more than `silhouette_background` of its
//      area at depth beyond the fruit is refused: it spans two touching fruit
//      or has grown over the background;
//   5. where the sphere's own projected outline holds at least
//      `sphere_agreement` (0.4) of the circle's inliers, the sphere agrees
//      with the image and keeps its diameter (from 3D, finer than the pixel
//      grid: on the synthetic trees, whose depth is clean, the sphere is
//      within 1-2 mm). z_f is the 5th percentile of the apple's depths.
// Measured (README, issue 12): GRAP 45 matched apples -2.3 +- 14.9 mm with the
// sphere, +2.3 +- 9.5 mm with this stage (fully visible: +3.9 +- 5.1 mm);
// synthetic trees 1.7 -> 1.9 mm (VGA) and 1.3 -> 3.1 mm (720p) s.
// The apple keeps its sphere's centre. Without a colour image, with fewer than
// 12 outline points, or with under a quarter of them on the circle, the
// sphere's diameter stands. `diameter_from = sphere` is the paper's reading.
#include <cstdint>
#include <opencv2/core/mat.hpp>
#include <vector>

#include "apples/apple_filters.h"
#include "apples/apple_types.h"
#include "framework/cancel.h"
#include "framework/cloud.h"
#include "framework/param_bindings.h"
#include "framework/params.h"
#include "rgbd/rgbd_frame.h"

namespace orchard::apples {

enum class DiameterSource { Silhouette, Sphere };

struct SilhouetteParams {
  DiameterSource source = DiameterSource::Silhouette;
  double band = 1.5;      // px: outline points this near the circle are its inliers
  int iterations = 200;   // RANSAC circles per apple
  double background = 0.03; // share of a circle's area allowed to show depth behind the fruit
  double agreement = 0.4; // the sphere is kept when its outline holds this share of the circle's inliers
  // Read from the stages that own them.
  double fruitMin = 0.05, fruitMax = 0.09;  // m (stage 4)
  std::uint64_t seed = 1;                   // stage 5
  static const ParamBindings<SilhouetteParams>& bindings();  // its parameters, each key once
  static const ParamSpecList& specs() { return bindings().specs(); }
};

// The colours of the image's rows: from the RGB-D frame's image when there is
// one, else from an organized cloud's colours. `available()` is false without
// either.
// With an RGB-D frame it also gives the raw depth rows: the cloud's z is
// counts x unit (rgbdToCloud), and 2 bytes a pixel are read where the cloud
// costs 12 (stage 7's colour pass is bound by memory, not arithmetic).
class ColourSource {
 public:
  ColourSource(const RgbdFrame* rgbd, const PointCloud& cloud);
  bool available() const { return width_ > 0; }
  int width() const { return width_; }
  int height() const { return height_; }
  // Row v of the frame's BGR image, or null when the colours are the cloud's;
  // row v of the cloud's 0xRRGGBB colours, or null when they are the image's.
  const std::uint8_t* bgrRow(int v) const { return rgbd_ ? rgbd_->color.ptr<std::uint8_t>(v) : nullptr; }
  const std::uint32_t* rgbRow(int v) const {
    return cloud_ ? cloud_->rgb.data() + static_cast<std::size_t>(v) * cloud_->width : nullptr;
  }
  // Row v of the frame's depth (0 = none), or null without an RGB-D frame.
  const std::uint16_t* depthRow(int v) const { return depth_ ? depth_->ptr<std::uint16_t>(v) : nullptr; }
  float depthUnit() const { return unit_; }

 private:
  const RgbdFrame* rgbd_ = nullptr;
  const PointCloud* cloud_ = nullptr;
  const cv::Mat* depth_ = nullptr;
  float unit_ = 0;
  int width_ = 0, height_ = 0;
};

// The front depth z_f and the radius in pixels give the sphere's radius, m.
double radiusFromSilhouette(double radiusPx, double frontDepth, double focal);

// Fits the silhouette circle of one apple (its `silhouette` member; valid =
// false when it cannot be measured) and, when valid, sets its diameter from it.
void measureSilhouette(Apple& apple, const PointCloud& cloud, const ColourSource& colour,
                       const ColourRule& colourRule, const CameraIntrinsics& k, const SilhouetteParams& p,
                       std::uint64_t stream);

// Stage 7 over every apple; with source = Sphere, or without intrinsics or
// colour, every apple keeps its sphere's diameter.
void measureDiameters(std::vector<Apple>& apples, const PointCloud& cloud, const RgbdFrame* rgbd,
                      const CameraIntrinsics* k, const ColorFilterParams& colourRule, const SilhouetteParams& p,
                      const CancelToken& cancel = {});

}  // namespace orchard::apples
