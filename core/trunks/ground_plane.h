#pragma once
// Stage 2: ground plane by RANSAC on XYZ_S with a least-squares refit on its
// inliers, and the ground frame it defines.
#include <cstdint>
#include <vector>

#include "framework/cancel.h"
#include "framework/param_bindings.h"
#include "framework/params.h"
#include "trunks/trunk_types.h"

namespace orchard::trunks {

// Axis conventions of input clouds. Body (REP-103): x forward, y left, z up.
// Optical (most stereo SDKs): x right, y down, z forward.
enum class InputFrame { Body, Optical };

struct GroundPlaneParams {
  InputFrame frame = InputFrame::Body;
  int iterations = 200;
  double threshold = 0.08;   // m, RANSAC inlier distance
  int scorePoints = 4000;    // hypotheses are scored on this many points of XYZ_S
  double maxTiltDeg = 40;    // max angle between the plane normal and the sensor's up axis
  bool refit = true;         // least-squares refit on all inliers of XYZ_S
  bool lowest = true;        // a hypothesis loses support for the points clearly below it (false: the paper)
  std::uint64_t seed = 1;
  static const ParamBindings<GroundPlaneParams>& bindings();  // its parameters, each key once
  static const ParamSpecList& specs() { return bindings().specs(); }
};

// Throws orchard::Error when no plane with enough support exists (e.g. the
// cloud has no ground in view). draws: the sample's draws from randomSample
// (point_draw.h); without them they are computed here.
GroundPlane fitGroundPlane(const std::vector<Eigen::Vector3f>& sample, const GroundPlaneParams& p,
                           const CancelToken& cancel = {}, const std::vector<std::uint32_t>* draws = nullptr);

// Least-squares plane through points (smallest principal axis of the covariance).
bool fitPlaneLeastSquares(const std::vector<Eigen::Vector3f>& pts, Eigen::Vector3f& normal, float& d);

// Rigid transform from input-cloud coordinates to the ground frame: origin on
// the plane below the sensor, z up along the plane normal, x along the sensor's
// heading projected onto the plane, y to the left.
Eigen::Isometry3f groundFromInput(const GroundPlane& plane, InputFrame frame);

Eigen::Vector3f upAxis(InputFrame frame);
Eigen::Vector3f headingAxis(InputFrame frame);

}  // namespace orchard::trunks
