#include "synth/reobserve_frame.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "framework/errors.h"

namespace orchard {

namespace {

constexpr double kPi = 3.14159265358979323846;

// Heights of the points within `radius` of (x, y), horizontally.
std::vector<float> heightsNear(const PointCloud& world, double x, double y, double radius) {
  std::vector<float> z;
  const double r2 = radius * radius;
  for (const auto& p : world.points)
    if (p.allFinite() && (p.x() - x) * (p.x() - x) + (p.y() - y) * (p.y() - y) <= r2) z.push_back(p.z());
  return z;
}

}  // namespace

double groundHeightAt(const PointCloud& world, double x, double y) {
  for (double radius : {1.0, 2.0, 4.0}) {
    std::vector<float> z = heightsNear(world, x, y, radius);
    if (z.size() < 10) continue;
    // The 5th percentile: below it lie only noise and the odd point under the
    // ground; above it trunks, grass and crowns.
    const auto k = z.begin() + static_cast<std::ptrdiff_t>(z.size() / 20);
    std::nth_element(z.begin(), k, z.end());
    return *k;
  }
  throw Error("no ground under x = " + std::to_string(x) + ", y = " + std::to_string(y) +
              ": the scan has no points within 4 m of there");
}

ReobservedFrame reobserveFrame(const PointCloud& world, const std::optional<FrameTruth>& worldTruth,
                               const SensorPose& pose, const VirtualCamera& camera, std::uint64_t seed) {
  ReobservedFrame out;
  out.pose = pose;
  out.cloud = reobserveCloud(world, pose, camera, seed);
  out.cloud.source = world.source;
  if (!worldTruth) return out;

  FrameTruth t = *worldTruth;
  t.trunks.clear();
  t.rejected.clear();  // rejection marks were of detections in another frame
  const double yaw = pose.yawDeg * kPi / 180, c = std::cos(yaw), s = std::sin(yaw);
  const double halfFov = camera.hfovDeg / 2 * kPi / 180;
  const Eigen::Isometry3d toWorld = sensorToWorld(pose, camera.opticalFrame);
  std::vector<Eigen::Vector3d> seen;
  for (const auto& p : out.cloud.points)
    if (p.allFinite()) seen.push_back(toWorld * p.cast<double>());
  for (const TrunkTruth& w : worldTruth->trunks) {
    const double dx = w.x - pose.x, dy = w.y - pose.y;
    TrunkTruth g = w;
    g.x = c * dx + s * dy;
    g.y = -s * dx + c * dy;
    const double range = std::hypot(g.x, g.y), bearing = std::atan2(g.y, g.x);
    const double radius = std::max(w.diameter, 0.1) / 2;
    const double halfWidth = std::asin(std::min(1.0, radius / std::max(range, radius)));
    if (g.x <= 0 || range > camera.maxRange || std::abs(bearing) - halfWidth > halfFov) continue;  // not in the view
    // Seen: re-observed points on the bare trunk (up to 2 m above its foot).
    double foot = 0;
    try {
      foot = groundHeightAt(world, w.x, w.y);
    } catch (const Error&) {
      foot = -1e9;  // no ground near it: any height counts
    }
    const double reach = radius + 0.05;
    int hits = 0;
    for (const auto& q : seen)
      if (std::hypot(q.x() - w.x, q.y() - w.y) <= reach && q.z() > foot + 0.1 && q.z() < foot + 2.0) ++hits;
    const bool cut = std::abs(bearing) + halfWidth > halfFov;  // its shadow is cut by the border too
    g.visible = w.visible && hits >= kSeenPoints && !cut;
    t.trunks.push_back(g);
  }
  out.truth = std::move(t);
  return out;
}

}  // namespace orchard
