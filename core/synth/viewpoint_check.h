#pragma once
// Does a cloud look like what one sensor at its origin saw? A terrestrial
// laser scan of a plot (several scans merged, in the plot's or a map's
// coordinates) does not: run as if a sensor saw it, the trunk detector finds
// "trees" behind the sensor and shadows that are not there. The GUI offers to
// re-observe such a cloud from a pose (reobserve_frame.h).
//
// Two tests, both about the origin (where a sensor's frame puts the sensor):
//  - it is far from the data (a map or plot frame: the nearest 1 % of points
//    farther than kFarOrigin);
//  - lines of sight from it pass through surfaces: a sensor sees the first
//    surface along each ray, so in a single view few points lie well behind
//    the nearest one in their direction (at depth edges only); a merged scan
//    seen from inside has points behind points everywhere.
#include <string>

#include "framework/cloud.h"

namespace orchard {

struct ViewpointCheck {
  bool singleView = true;   // false: not what one sensor at the origin saw
  std::string reason;       // why not, for the user (empty when singleView)
  double nearestRange = 0;  // m: the 1st percentile of the points' distance to the origin
  double behindFraction = 0;  // share of points well behind the nearest one in their direction
  std::size_t points = 0;     // finite points looked at
};

inline constexpr double kFarOrigin = 25;        // m
inline constexpr double kMaxBehindFraction = 0.3;

// Deterministic; looks at up to 200,000 points (an even subsample).
ViewpointCheck checkViewpoint(const PointCloud& cloud);

}  // namespace orchard
