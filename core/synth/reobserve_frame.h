#pragma once
// A scan that is not one sensor's view (a plot scan, a map) seen from a pose
// as a frame the trunk pipeline can read: the re-observed cloud and the
// scan's tree map carried into the frame's ground frame. The GUI's "view it
// as a sensor" and `orchardlab-cli sensor reobserve` both use it.
//
// A scan's tree map (its sidecar) is read in the scan's own x, y: a forester's
// inventory of the plot. The frame's ground frame has its origin below the
// sensor and x along the heading (the pitch does not turn it), as the
// pipeline's detections and the synthetic orchards' truth.
#include <cstdint>
#include <optional>

#include "annotation/frame_truth.h"
#include "framework/cloud.h"
#include "synth/orchard_scene.h"

namespace orchard {

// The ground's height under (x, y) (forestry::GroundGrid: the median of the
// ground points of its 1 m cell). Throws orchard::Error more than
// kGroundReach outside the scan.
double groundHeightAt(const PointCloud& world, double x, double y);
inline constexpr double kGroundReach = 4;  // m

struct ReobservedFrame {
  PointCloud cloud;  // organized, sensor body frame
  std::optional<FrameTruth> truth;  // in the frame's ground frame; none without a tree map
  SensorPose pose;
};

// Trunks of `worldTruth` outside the view (behind, beyond the range, out of
// the field of view) are left out; those in the view but hidden (fewer than
// kSeenPoints re-observed points on their bare part, kSeenReturns for a
// spinning LiDAR) or cut by the image's
// side border are kept as not visible -- neither a miss nor, when detected,
// a false positive, as for the synthetic orchards.
ReobservedFrame reobserveFrame(const PointCloud& world, const std::optional<FrameTruth>& worldTruth,
                               const SensorPose& pose, const VirtualCamera& camera, std::uint64_t seed);

inline constexpr int kSeenPoints = 25;
// A spinning LiDAR's: its cells are ~80 times a 720p pixel (OrchardSceneOptions::minVisibleReturns).
inline constexpr int kSeenReturns = 4;

}  // namespace orchard
