#pragma once
// Pre-processing (paper section 2.2.2): the distance filter keeping the near
// tree row, then the colour filter of Bulanon et al. (2002) on normalised
// r = R/(R+G+B), g = G/(R+G+B):
//   [d1; d2] = [[c11, c12]; [c21, c22]] [r; g] + [o1; o2],   keep d1 > 0 and d2 > 0
// The paper's Eq. (3) has no constant term: o1 = o2 = 0 by default, kept as
// parameters so a colour threshold can be shifted without rotating it.
#include "apples/apple_types.h"
#include "framework/cancel.h"
#include "framework/cloud.h"
#include "framework/param_bindings.h"
#include "framework/params.h"

namespace orchard::apples {

struct DistanceFilterParams {
  // Camera-frame box; the paper's camera stood ~1 m from the row and the Kinect
  // sees from 0.8 m. The paper gives no numbers: these keep 0.3-2.0 m in depth
  // (the labelled apples of the GRAP recordings' near row lie at 1.0-1.9 m)
  // and leave x, y open.
  double xMin = -10, xMax = 10, yMin = -10, yMax = 10, zMin = 0.3, zMax = 2.0;
  static const ParamBindings<DistanceFilterParams>& bindings();  // its parameters, each key once
  static const ParamSpecList& specs() { return bindings().specs(); }
};

struct ColorFilterParams {
  double c11 = 0.09, c12 = -0.11, c21 = 0.12, c22 = -0.06;  // paper's Eq. (3)
  double o1 = 0, o2 = 0;
  static const ParamBindings<ColorFilterParams>& bindings();  // its parameters, each key once
  static const ParamSpecList& specs() { return bindings().specs(); }
  // d1 > 0 and d2 > 0 for the colour; black (R+G+B = 0) is never kept.
  // Inline: stage 2 and stage 7 call it per pixel.
  bool keep(std::uint8_t r, std::uint8_t g, std::uint8_t b) const {
    const double s = static_cast<double>(r) + g + b;
    if (s <= 0) return false;
    // d_i > 0 with r = R/s, g = G/s is, multiplied by s > 0, c_i1 R + c_i2 G + o_i s > 0:
    // no division per point.
    return c11 * r + c12 * g + o1 * s > 0 && c21 * r + c22 * g + o2 * s > 0;
  }
};

// P_d: indices of finite points inside the box.
IndexList distanceFilter(const PointCloud& cloud, const DistanceFilterParams& p, const CancelToken& cancel = {});
// P_r: the indices of `in` whose colour passes. Throws Error when the cloud has no colour.
IndexList colorFilter(const PointCloud& cloud, const IndexList& in, const ColorFilterParams& p,
                      const CancelToken& cancel = {});

}  // namespace orchard::apples
