#pragma once
// Pre-processing (paper section 2.2.2): the distance filter keeping the near
// tree row, then the colour filter of Bulanon et al. (2002) on normalised
// r = R/(R+G+B), g = G/(R+G+B):
//   [d1; d2] = [[c11, c12]; [c21, c22]] [r; g] + [o1; o2],   keep d1 > 0 and d2 > 0
// The paper's Eq. (3) has no constant term: o1 = o2 = 0 by default, kept as
// parameters so a colour threshold can be shifted without rotating it.
#include <cstdint>
#include <vector>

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
  // d_i > 0 with r = R/s, g = G/s is, multiplied by s > 0, c_i1 R + c_i2 G + o_i s > 0:
  // no division per point; o_i s folded into the coefficients. In float, as
  // stage 2 has always computed it (a colour on the line d_i = 0, such as
  // R:G = 11:9, falls on one side in float and on the other in double; one
  // definition keeps stages 2 and 7 on the same side).
  bool keep(std::uint8_t r, std::uint8_t g, std::uint8_t b) const {
    const auto R = static_cast<float>(r), G = static_cast<float>(g), B = static_cast<float>(b);
    const auto a1 = static_cast<float>(c11 + o1), b1 = static_cast<float>(c12 + o1), e1 = static_cast<float>(o1);
    const auto a2 = static_cast<float>(c21 + o2), b2 = static_cast<float>(c22 + o2), e2 = static_cast<float>(o2);
    return R + G + B > 0 && a1 * R + b1 * G + e1 * B > 0 && a2 * R + b2 * G + e2 * B > 0;
  }
};

// The colour rule as one table lookup per pixel, for stage 2 and stage 7 alike.
// With o1 = o2 = 0 (the paper's Eq. 3) the signs of d1, d2 depend on R and G
// only: B enters through R + G + B, a positive factor, so a 256 x 256 table
// built from keep() holds the rule exactly (R = G = 0 is never kept, as
// keep() says). With offsets it is keep() itself.
class ColourRule {
 public:
  explicit ColourRule(const ColorFilterParams& p);
  bool keep(std::uint8_t r, std::uint8_t g, std::uint8_t b) const {
    return table_.empty() ? p_.keep(r, g, b) : table_[static_cast<std::size_t>(r) << 8 | g] != 0;
  }

 private:
  ColorFilterParams p_;
  std::vector<std::uint8_t> table_;
};

// P_d: indices of finite points inside the box.
IndexList distanceFilter(const PointCloud& cloud, const DistanceFilterParams& p, const CancelToken& cancel = {});
// P_r: the indices of `in` whose colour passes. Throws Error when the cloud has no colour.
IndexList colorFilter(const PointCloud& cloud, const IndexList& in, const ColorFilterParams& p,
                      const CancelToken& cancel = {});

}  // namespace orchard::apples
