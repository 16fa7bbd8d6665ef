#pragma once
// Stage 3: XYZ_P = every point of the full cloud within T_p of the ground
// plane, expressed in the ground frame (ground at z = 0). The sample XYZ_S is
// moved to the ground frame too, for the density map of stage 6.
#include <cstdint>
#include <Eigen/Geometry>
#include <vector>

#include "framework/cancel.h"
#include "framework/cloud.h"
#include "framework/params.h"

namespace orchard::trunks {

struct GroundExtractParams {
  double tP = 0.25;  // T_p, m
  static ParamSpecList specs();
};

// Range and bearing are computed once here: stages 4 and 6 need only those.
struct PolarPoint {
  float range;    // horizontal distance from the ground-frame origin, m
  float bearing;  // degrees, positive to the left (atan2(y, x))
};

struct ExtractedGround {
  std::vector<std::uint32_t> indices;  // into the input cloud (for colouring by stage)
  std::vector<PolarPoint> polar;       // XYZ_P in polar ground coordinates
  std::vector<PolarPoint> samplePolar; // XYZ_S in polar ground coordinates...
  std::vector<float> sampleHeight;     // ...and height above the plane, m
};

ExtractedGround extractGround(const PointCloud& cloud, const std::vector<Eigen::Vector3f>& sample,
                              const Eigen::Isometry3f& groundFromInput, const GroundExtractParams& p,
                              const CancelToken& cancel = {});

}  // namespace orchard::trunks
