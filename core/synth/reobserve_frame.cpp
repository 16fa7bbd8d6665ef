#include "synth/reobserve_frame.h"

#include <algorithm>
#include <cmath>
#include <unordered_map>
#include <vector>

#include "forestry/ground_grid.h"
#include "framework/errors.h"

namespace orchard {

namespace {

constexpr double kPi = 3.14159265358979323846;

// The seen points in world coordinates, bucketed by 0.5 m horizontal cells,
// so each trunk counts its points among its neighbours only.
class SeenPoints {
 public:
  explicit SeenPoints(std::vector<Eigen::Vector3d> points) : points_(std::move(points)) {
    for (std::size_t i = 0; i < points_.size(); ++i) cells_[key(points_[i].x(), points_[i].y())].push_back(i);
  }
  template <class F>
  void near(double x, double y, double reach, F&& f) const {
    const long c0 = cell(x - reach), c1 = cell(x + reach), r0 = cell(y - reach), r1 = cell(y + reach);
    for (long c = c0; c <= c1; ++c)
      for (long r = r0; r <= r1; ++r)
        if (const auto it = cells_.find(c * kStride + r); it != cells_.end())
          for (std::size_t i : it->second) f(points_[i]);
  }

 private:
  static constexpr double kCell = 0.5;
  static constexpr long kStride = 1L << 31;
  static long cell(double v) { return static_cast<long>(std::floor(v / kCell)); }
  static long key(double x, double y) { return cell(x) * kStride + cell(y); }
  std::vector<Eigen::Vector3d> points_;
  std::unordered_map<long, std::vector<std::size_t>> cells_;
};

}  // namespace

double groundHeightAt(const PointCloud& world, double x, double y) {
  const forestry::GroundGrid ground(world);
  if (ground.distanceOutside(x, y) > kGroundReach)
    throw Error("no ground under x = " + std::to_string(x) + ", y = " + std::to_string(y) + ": the scan ends more than " +
                std::to_string(static_cast<int>(kGroundReach)) + " m from there");
  return ground.groundAt(x, y);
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
  // A spinning LiDAR's full turn has no border to cut a shadow.
  const bool fullTurn = camera.spinning && camera.hfovDeg >= 360 - 1e-9;
  const int seenNeeded = camera.spinning ? kSeenReturns : kSeenPoints;
  const Eigen::Isometry3d toWorld = sensorToWorld(pose, camera.opticalFrame);
  std::vector<Eigen::Vector3d> seenWorld;
  for (const auto& p : out.cloud.points)
    if (p.allFinite()) seenWorld.push_back(toWorld * p.cast<double>());
  const SeenPoints seen(std::move(seenWorld));
  const forestry::GroundGrid ground(world);
  for (const TrunkTruth& w : worldTruth->trunks) {
    const double dx = w.x - pose.x, dy = w.y - pose.y;
    TrunkTruth g = w;
    g.x = c * dx + s * dy;
    g.y = -s * dx + c * dy;
    const double range = std::hypot(g.x, g.y), bearing = std::atan2(g.y, g.x);
    const double radius = std::max(w.diameter, 0.1) / 2;
    const double halfWidth = std::asin(std::min(1.0, radius / std::max(range, radius)));
    if ((!fullTurn && g.x <= 0) || range > camera.maxRange || std::abs(bearing) - halfWidth > halfFov)
      continue;  // not in the view
    // Seen: re-observed points on the bare trunk (up to 2 m above its foot).
    const double foot = ground.distanceOutside(w.x, w.y) > kGroundReach ? -1e9 : ground.groundAt(w.x, w.y);
    const double reach = radius + 0.05;
    int hits = 0;
    seen.near(w.x, w.y, reach, [&](const Eigen::Vector3d& q) {
      hits += std::hypot(q.x() - w.x, q.y() - w.y) <= reach && q.z() > foot + 0.1 && q.z() < foot + 2.0;
    });
    const bool cut = !fullTurn && std::abs(bearing) + halfWidth > halfFov;  // its shadow is cut by the border too
    g.visible = w.visible && hits >= seenNeeded && !cut;
    t.trunks.push_back(g);
  }
  out.truth = std::move(t);
  return out;
}

}  // namespace orchard
