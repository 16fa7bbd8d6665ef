#pragma once
// Stage 6's test that a located trunk goes on above the trunk zone
// (trunk_rise; see tree_selection.h): a tree's stem continues into its crown,
// so something stands over it from kRiseGap above the zone to trunk_rise
// higher -- within kRiseRadius of its line of sight, or a leafy crown's front
// up to kCrownDepth nearer the sensor, which hides the stem. Shrubs,
// regrowth and stumps that fill the zone end below. It is asked only where
// the view sees that band over the trunk.
#include <cmath>
#include <cstdint>
#include <vector>

#include "trunks/sampling_density.h"
#include "trunks/trunk_types.h"

namespace orchard::trunks {

struct SelectionParams;

// Points of XYZ_S in one height band, gathered once per run (parallel
// arrays), each with the weight the sampling model gives it.
struct ZonePoints {
  std::vector<float> range, bearing, height, weight;
  float low = 0, high = 0;  // the band
  const SamplingDensity* sampling = nullptr;
};

inline constexpr double kRiseRadius = 0.5;   // m across the trunk's line of sight
inline constexpr double kRiseGap = 0.15;     // m: the band starts this far above the trunk zone
inline constexpr float kMinRiseShare = 0.25f;
// A leafy crown hides the stem above the zone behind its own front, up to a
// crown's radius nearer the sensor: what stands over the trunk is looked for
// in that depth along its line of sight.
inline constexpr double kCrownDepth = 2.0;  // m
// The band is taken as hidden when what lies on its lines of sight weighs as
// much as the trunk's zone points: about an eighth of the band's window over
// a 0.25 m trunk (1 m wide, 0.6 m tall), a crown's edge or a stem in front.
inline constexpr float kHiddenShare = 1.0f;

// The band over the trunk zone, its points by column of I_N, and per column
// the steepest slope (height above the sensor over range) the view saw,
// which says how high it sees at each range.
struct RiseEvidence {
  ZonePoints above;
  std::vector<std::uint32_t> columnStart, order;  // above's points, column by column
  std::vector<float> topSlope;                    // per column of I_N
  float sensorHeight = 0;

  void start(const PolarGeometry& g, float sensorAbovePlane) {
    topSlope.assign(static_cast<std::size_t>(g.cols), -INFINITY);
    sensorHeight = sensorAbovePlane;
  }
  // A point of XYZ_S in column col (compared before dividing: a new steepest
  // point is rare).
  void see(int col, float height, float range) {
    if (!(range > 0.3f)) return;
    float& s = topSlope[static_cast<std::size_t>(col)];
    const float up = height - sensorHeight;
    if (up > s * range) s = up / range;
  }
  // Buckets `above` by column of g, once its points are in.
  void bucket(const PolarGeometry& g);
};

// The weight of what stands above a located trunk over its own zone weight;
// -1 when not asked: trunk_rise 0, the band's middle above what the view sees
// over the trunk (a camera pitched down, near by), or the band hidden behind
// something nearer (along a row in leaf, the near crowns hide the far ones,
// under which the trunks still show).
float riseShareOf(const TrunkDetection& t, float zoneWeight, const RiseEvidence& ev, const PolarGeometry& g,
                  const SelectionParams& p);

}  // namespace orchard::trunks
