#include "apples/apple_filters.h"

#include "framework/errors.h"

namespace orchard::apples {

const ParamBindings<DistanceFilterParams>& DistanceFilterParams::bindings() {
  const DistanceFilterParams d;
  auto bound = [](const char* key, const char* label, double def, const char* help) {
    return ParamSpec::real(key, label, def, -10, 10, 0.01, "m", help);
  };
  static const auto bindings = ParamBindings<DistanceFilterParams>()
      .add(&DistanceFilterParams::xMin, bound("x_min", "Distance filter x min", d.xMin, "Camera frame (x right): points left of this are dropped."))
      .add(&DistanceFilterParams::xMax, bound("x_max", "Distance filter x max", d.xMax, "Camera frame (x right): points right of this are dropped."))
      .add(&DistanceFilterParams::yMin, bound("y_min", "Distance filter y min", d.yMin, "Camera frame (y down): points above this are dropped."))
      .add(&DistanceFilterParams::yMax, bound("y_max", "Distance filter y max", d.yMax, "Camera frame (y down): points below this are dropped."))
      .add(&DistanceFilterParams::zMin, ParamSpec::real("z_min", "Distance filter z min (depth)", d.zMin, 0, 20, 0.01, "m",
                      "Nearest depth kept. The paper keeps the tree row nearest the camera (~1 m away) "
                      "and gives no number."))
      .add(&DistanceFilterParams::zMax, ParamSpec::real("z_max", "Distance filter z max (depth)", d.zMax, 0, 20, 0.01, "m",
                      "Farthest depth kept: set it between the near row and the rows behind it, so apples "
                      "of the other side and of other rows are not counted."));
  return bindings;
}

const ParamBindings<ColorFilterParams>& ColorFilterParams::bindings() {
  const ColorFilterParams c;
  auto coeff = [](const char* key, const char* label, double def, const char* help) {
    return ParamSpec::real(key, label, def, -2, 2, 0.005, "", help);
  };
  static const auto bindings = ParamBindings<ColorFilterParams>()
      .add(&ColorFilterParams::c11, coeff("color_c11", "d1 coefficient of r", c.c11, "Eq. (3): d1 = c11 r + c12 g + o1 (paper 0.09)."))
      .add(&ColorFilterParams::c12, coeff("color_c12", "d1 coefficient of g", c.c12, "Eq. (3): d1 = c11 r + c12 g + o1 (paper -0.11)."))
      .add(&ColorFilterParams::c21, coeff("color_c21", "d2 coefficient of r", c.c21, "Eq. (3): d2 = c21 r + c22 g + o2 (paper 0.12)."))
      .add(&ColorFilterParams::c22, coeff("color_c22", "d2 coefficient of g", c.c22, "Eq. (3): d2 = c21 r + c22 g + o2 (paper -0.06)."))
      .add(&ColorFilterParams::o1, coeff("color_o1", "d1 offset", c.o1, "Constant of d1; the paper's Eq. (3) has none (0)."))
      .add(&ColorFilterParams::o2, coeff("color_o2", "d2 offset", c.o2, "Constant of d2; the paper's Eq. (3) has none (0)."));
  return bindings;
}

ColourRule::ColourRule(const ColorFilterParams& p) : p_(p) {
  if (p.o1 != 0 || p.o2 != 0) return;
  table_.resize(256 * 256);
  for (int r = 0; r < 256; ++r)
    for (int g = 0; g < 256; ++g)
      table_[static_cast<std::size_t>(r) << 8 | static_cast<std::size_t>(g)] =
          p.keep(static_cast<std::uint8_t>(r), static_cast<std::uint8_t>(g), 0) ? 1 : 0;
}

IndexList distanceFilter(const PointCloud& cloud, const DistanceFilterParams& p, const CancelToken& cancel) {
  IndexList out;
  const auto xMin = static_cast<float>(p.xMin), xMax = static_cast<float>(p.xMax);
  const auto yMin = static_cast<float>(p.yMin), yMax = static_cast<float>(p.yMax);
  const auto zMin = static_cast<float>(p.zMin), zMax = static_cast<float>(p.zMax);
  const std::size_t n = cloud.size();
  out.reserve(n / 4);
  for (std::size_t i = 0; i < n; ++i) {
    if ((i & 0xFFFFF) == 0) cancel.check();
    const Eigen::Vector3f& q = cloud.points[i];
    // NaN fails every comparison, so missing points drop out here.
    if (q.z() >= zMin && q.z() <= zMax && q.x() >= xMin && q.x() <= xMax && q.y() >= yMin && q.y() <= yMax)
      out.push_back(static_cast<std::uint32_t>(i));
  }
  return out;
}

IndexList colorFilter(const PointCloud& cloud, const IndexList& in, const ColorFilterParams& p,
                      const CancelToken& cancel) {
  if (!cloud.hasColor() || cloud.rgb.size() != cloud.size())
    throw Error((cloud.source.empty() ? std::string("cloud") : cloud.source) +
                ": the apple pipeline needs a coloured cloud (no rgb per point)");
  const ColourRule rule(p);
  IndexList out;
  out.reserve(in.size() / 4);
  for (std::size_t k = 0; k < in.size(); ++k) {
    if ((k & 0xFFFFF) == 0) cancel.check();
    const std::uint32_t c = cloud.rgb[in[k]];
    if (rule.keep(static_cast<std::uint8_t>(c >> 16), static_cast<std::uint8_t>(c >> 8), static_cast<std::uint8_t>(c)))
      out.push_back(in[k]);
  }
  return out;
}

}  // namespace orchard::apples
