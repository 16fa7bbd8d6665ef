#include "synth/viewpoint_check.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <unordered_map>
#include <vector>

namespace orchard {

namespace {

constexpr std::size_t kMaxPoints = 200000;
constexpr double kBinDeg = 0.5;  // direction bins: about a camera's 20 pixels at 1280 px / 90°
// "Well behind": farther than the bin's nearest point by this much. The
// relative part covers a bin straddling a slanted surface (ground at grazing
// incidence spans 10-20 % of range within half a degree), the absolute part
// range noise near the sensor.
constexpr double kBehindRelative = 0.25, kBehindAbsolute = 0.5;

}  // namespace

ViewpointCheck checkViewpoint(const PointCloud& cloud) {
  ViewpointCheck c;
  std::vector<Eigen::Vector3f> pts;
  std::size_t finite = 0;
  for (const auto& p : cloud.points) finite += p.allFinite();
  const std::size_t step = std::max<std::size_t>(1, finite / kMaxPoints);
  std::size_t k = 0;
  for (const auto& p : cloud.points)
    if (p.allFinite() && k++ % step == 0) pts.push_back(p);
  c.points = pts.size();
  if (pts.size() < 100) return c;  // too little to tell

  std::vector<float> range(pts.size());
  for (std::size_t i = 0; i < pts.size(); ++i) range[i] = pts[i].norm();
  std::vector<float> sorted = range;
  const auto nth = sorted.begin() + static_cast<std::ptrdiff_t>(sorted.size() / 100);
  std::nth_element(sorted.begin(), nth, sorted.end());
  c.nearestRange = *nth;

  // Nearest range per direction bin, then the points well behind it. The bins
  // are over azimuth and elevation, so any sensor orientation (body or optical
  // axes, a spinning LiDAR's full circle) is looked at the same way.
  const auto binOf = [](const Eigen::Vector3f& p) {
    const double az = std::atan2(p.y(), p.x()) * 180 / M_PI + 180;
    const double el = std::atan2(p.z(), std::hypot(p.x(), p.y())) * 180 / M_PI + 90;
    return static_cast<long>(az / kBinDeg) * 1000 + static_cast<long>(el / kBinDeg);
  };
  std::unordered_map<long, float> nearest;
  nearest.reserve(pts.size());
  for (std::size_t i = 0; i < pts.size(); ++i) {
    if (range[i] < 1e-3f) continue;
    auto [it, inserted] = nearest.try_emplace(binOf(pts[i]), range[i]);
    if (!inserted) it->second = std::min(it->second, range[i]);
  }
  std::size_t behind = 0, looked = 0;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    if (range[i] < 1e-3f) continue;
    const float first = nearest[binOf(pts[i])];
    behind += range[i] > first * (1 + kBehindRelative) + kBehindAbsolute;
    ++looked;
  }
  c.behindFraction = looked ? static_cast<double>(behind) / looked : 0;

  char text[256];
  if (c.nearestRange > kFarOrigin) {
    c.singleView = false;
    std::snprintf(text, sizeof text,
                  "the origin is %.0f m from the nearest points: the cloud is in a map or plot frame, "
                  "not a sensor's",
                  c.nearestRange);
    c.reason = text;
  } else if (c.behindFraction > kMaxBehindFraction) {
    c.singleView = false;
    std::snprintf(text, sizeof text,
                  "%.0f %% of the points lie behind other points as seen from the origin: no single sensor "
                  "there saw them (a merged or plot scan?)",
                  100 * c.behindFraction);
    c.reason = text;
  }
  return c;
}

}  // namespace orchard
