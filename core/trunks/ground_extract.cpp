#include "trunks/ground_extract.h"

#include <cmath>

#include "trunks/fast_math.h"

namespace orchard::trunks {

ParamSpecList GroundExtractParams::specs() {
  return {ParamSpec::real("t_p", "T_p - plane distance", 0.25, 0.01, 2, 0.01, "m",
                          "Points of the full cloud closer than this to the ground plane form XYZ_P, "
                          "the ground seen by the polar images (paper: 0.25 m).")};
}

namespace {
constexpr float kRadToDeg = 57.2957795f;

inline PolarPoint toPolar(float x, float y) {
  return {std::sqrt(x * x + y * y), fastAtan2(y, x) * kRadToDeg};
}
}  // namespace

ExtractedGround extractGround(const PointCloud& cloud, const std::vector<Eigen::Vector3f>& sample,
                              const Eigen::Isometry3f& T, const GroundExtractParams& p,
                              const CancelToken& cancel) {
  ExtractedGround out;
  const Eigen::Matrix3f R = T.linear();
  const Eigen::Vector3f t = T.translation();
  const float tp = static_cast<float>(p.tP);
  // Only the height row is needed to decide; x and y only for ground points.
  const Eigen::Vector3f rz = R.row(2);
  const float tz = t.z();
  const auto& pts = cloud.points;
  out.indices.reserve(pts.size() / 2);
  out.polar.reserve(pts.size() / 2);
  const std::size_t n = pts.size();
  for (std::size_t i = 0; i < n; ++i) {
    if ((i & 0x3FFFF) == 0) cancel.check();
    const Eigen::Vector3f& q = pts[i];
    const float z = rz.dot(q) + tz;
    if (!(std::fabs(z) <= tp)) continue;  // also rejects NaN
    const float x = R.row(0).dot(q) + t.x();
    const float y = R.row(1).dot(q) + t.y();
    out.indices.push_back(static_cast<std::uint32_t>(i));
    out.polar.push_back(toPolar(x, y));
  }
  cancel.check();
  out.samplePolar.resize(sample.size());
  out.sampleHeight.resize(sample.size());
  for (std::size_t i = 0; i < sample.size(); ++i) {
    const Eigen::Vector3f g = R * sample[i] + t;
    out.samplePolar[i] = toPolar(g.x(), g.y());
    out.sampleHeight[i] = g.z();
  }
  return out;
}

}  // namespace orchard::trunks
