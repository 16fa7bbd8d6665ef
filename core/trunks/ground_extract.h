#pragma once
// Stage 3: XYZ_P = every point of the full cloud within T_p of the ground
// plane (or of the terrain fitted from it, terrain.h), expressed in the
// ground frame (the plane at z = 0). The sample XYZ_S is
// moved to the ground frame too, for the density map of stage 6.
#include <Eigen/Geometry>
#include <cstdint>
#include <vector>

#include "framework/cancel.h"
#include "framework/cloud.h"
#include "framework/overwrite_vector.h"
#include "framework/param_bindings.h"
#include "framework/params.h"
#include "trunks/ground_plane.h"
#include "trunks/terrain.h"

namespace orchard::trunks {

struct GroundExtractParams {
  double tP = 0.25;  // T_p, m
  bool measureSampling = true;  // see sampling_density.h; false = the paper (counts are counts)
  bool followTerrain = true;    // see terrain.h; false = the paper (the ground is the plane)
  InputFrame frame = InputFrame::Body;  // stage 2's: which axis is forward, for the view of an unorganized cloud
  static const ParamBindings<GroundExtractParams>& bindings();  // its parameters, each key once
  static const ParamSpecList& specs() { return bindings().specs(); }
};

// Points in polar ground coordinates, as parallel arrays (the loops over them
// vectorise). Range and bearing are computed once, here: stages 4 and 6 need
// nothing else.
struct PolarPoints {
  // Sized, then written whole by one pass (framework/overwrite_vector.h).
  OverwriteVector<float> range;    // horizontal distance from the ground-frame origin, m
  OverwriteVector<float> bearing;  // degrees, positive to the left (atan2(y, x))
  std::size_t size() const { return range.size(); }
  void resize(std::size_t n) {
    range.resize(n);
    bearing.resize(n);
  }
  void push_back(float r, float b) {
    range.push_back(r);
    bearing.push_back(b);
  }
};

// The sensor's field of view on the ground: where the rays of the image's
// first and last columns meet the ground plane, as (range, bearing) samples
// sorted by range. For an organized cloud, the rays of those columns' own
// points. For an unorganized one, a pinhole camera's side planes from the
// points themselves (XYZ_S): every point lies between them, so the extremes of
// the points' horizontal slopes (left / forward) are the planes, and the extremes
// of their vertical slopes bound the rays on them; the same view as the grid
// gives, for a camera. Empty when the points are not all ahead of the sensor
// (a spinning LiDAR, a merged map): then no view is assumed.
struct FieldOfView {
  std::vector<std::pair<float, float>> left, right;  // left: larger bearings
  bool known() const { return left.size() >= 2 && right.size() >= 2; }
  // Bearing limits of the view at a range (nearest sample beyond the ends).
  void limitsAt(float range, float& bearingLeft, float& bearingRight) const;
};

struct ExtractedGround {
  FieldOfView fov;
  OverwriteVector<std::uint32_t> indices;  // XYZ_P as indices into the input cloud (colouring by stage)
  PolarPoints polar;                   // XYZ_P in polar ground coordinates
  PolarPoints samplePolar;             // XYZ_S in polar ground coordinates...
  OverwriteVector<float> sampleHeight; // ...and height above the plane, m
  float sensorHeight = 0;              // the sensor above the plane (over the ground frame's origin), m
  Terrain terrain;                     // the surface XYZ_P is within T_p of (flat: the plane)
};

// draws: the sample's (randomSample), which choose the terrain's fit points.
ExtractedGround extractGround(const PointCloud& cloud, const std::vector<Eigen::Vector3f>& sample,
                              const Eigen::Isometry3f& groundFromInput, const GroundExtractParams& p,
                              const CancelToken& cancel = {}, const std::vector<std::uint32_t>* draws = nullptr);

// x, y (ground frame) -> range, bearing in degrees; vectorised.
void toPolar(const float* x, const float* y, std::size_t n, float* range, float* bearing);

}  // namespace orchard::trunks
