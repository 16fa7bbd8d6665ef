#include "trunks/trunk_rise.h"

#include <algorithm>

#include "trunks/tree_selection.h"

namespace orchard::trunks {

void RiseEvidence::bucket(const PolarGeometry& g) {
  // Counting sort by column (a point outside the image's columns is left out).
  const float invTheta = static_cast<float>(1.0 / g.thetaDeg), top = static_cast<float>(g.bearingMaxDeg);
  columnStart.assign(static_cast<std::size_t>(g.cols) + 1, 0);
  std::vector<int> colOf(above.range.size());
  for (std::size_t i = 0; i < colOf.size(); ++i) {
    colOf[i] = static_cast<int>((top - above.bearing[i]) * invTheta);
    if (colOf[i] >= 0 && colOf[i] < g.cols) ++columnStart[static_cast<std::size_t>(colOf[i]) + 1];
  }
  for (std::size_t c = 1; c < columnStart.size(); ++c) columnStart[c] += columnStart[c - 1];
  order.resize(columnStart.back());
  std::vector<std::uint32_t> fill(columnStart.begin(), columnStart.end() - 1);
  for (std::size_t i = 0; i < colOf.size(); ++i)
    if (colOf[i] >= 0 && colOf[i] < g.cols) order[fill[static_cast<std::size_t>(colOf[i])]++] = static_cast<std::uint32_t>(i);
}

float riseShareOf(const TrunkDetection& t, float zoneWeight, const RiseEvidence& ev, const PolarGeometry& g,
                  const SelectionParams& p) {
  if (p.rise <= 0 || ev.topSlope.empty() || !(zoneWeight > 0)) return -1;
  const double halfDeg = std::atan2(kRiseRadius, std::max(t.range, kRiseRadius)) * 180 / M_PI;
  const int c0 = std::clamp(g.colOfBearing(t.bearingDeg + halfDeg), 0, g.cols - 1);
  const int c1 = std::clamp(g.colOfBearing(t.bearingDeg - halfDeg), 0, g.cols - 1);
  const double middle = p.trunkZoneHigh + kRiseGap + 0.5 * p.rise;
  const float need = static_cast<float>((middle - ev.sensorHeight) / std::max(0.3, t.range - kRiseRadius));
  float seen = -INFINITY;
  for (int c = c0; c <= c1; ++c) seen = std::max(seen, ev.topSlope[static_cast<std::size_t>(c)]);
  if (seen < need) return -1;
  // The band's lines of sight over the trunk: what lies on them nearer than a
  // crown's depth hides the band.
  const double depth = std::max(0.3, t.range - kRiseRadius);
  const double slopeLo = (p.trunkZoneHigh + kRiseGap - ev.sensorHeight) / depth;
  const double slopeHi = (p.trunkZoneHigh + kRiseGap + p.rise - ev.sensorHeight) / depth;
  const ZonePoints& above = ev.above;
  float weight = 0, hidden = 0;
  for (int c = c0; c <= c1; ++c)
    for (std::uint32_t k = ev.columnStart[static_cast<std::size_t>(c)]; k < ev.columnStart[static_cast<std::size_t>(c) + 1]; ++k) {
      const std::uint32_t i = ev.order[k];
      // Along and across the trunk's line of sight; the window is at most
      // +-atan(0.5 m / 0.5 m) wide, where these series err by under 1e-3 of r.
      const double r = above.range[i], a = (above.bearing[i] - t.bearingDeg) * (M_PI / 180), a2 = a * a;
      const double along = r * (1 - a2 / 2 + a2 * a2 / 24), across = r * a * (1 - a2 / 6 + a2 * a2 / 120);
      if (along <= t.range - kCrownDepth) {
        const double slope = (above.height[i] - ev.sensorHeight) / above.range[i];
        if (slope >= slopeLo && slope <= slopeHi) hidden += above.weight[i];
      } else if (std::fabs(across) < kRiseRadius && along < t.range + kRiseRadius) {
        weight += above.weight[i];
      }
    }
  if (hidden > kHiddenShare * zoneWeight) return -1;
  return weight / zoneWeight;
}

}  // namespace orchard::trunks
