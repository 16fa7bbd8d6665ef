#pragma once
// Builds the world of a synthetic orchard frame (internal to core/synth): the
// terrain, the trees (trunks, branches, leaf clumps), grass and obstacles, and
// where the camera stands.
#include <Eigen/Core>
#include <vector>

#include "synth/orchard_scene.h"
#include "synth/scene_geometry.h"

namespace orchard::synth {

struct TreeInfo {
  Eigen::Vector3d base;     // world: where the trunk axis meets the mean terrain plane
  double diameter = 0;      // m, nominal (the trunk flares 6 % below and tapers above)
  double canopyBottom = 0;  // m above the plane; trunk pixels above it are not counted
};

// World placement of the camera. The ground frame has its origin at `foot`,
// the orthogonal projection of the camera centre onto the mean plane, z along
// the plane normal and x along the heading projected onto the plane.
struct CameraRig {
  Eigen::Vector3d foot{0, 0, 0};
  Eigen::Vector3d centre{0, 0, 0};
  Eigen::Matrix3d groundToWorld = Eigen::Matrix3d::Identity();
  Eigen::Matrix3d bodyToWorld = Eigen::Matrix3d::Identity();
  Eigen::Matrix3d bodyToGround = Eigen::Matrix3d::Identity();  // the pitch
  double height = 0;  // camera centre above the plane, along its normal
};

struct OrchardWorld {
  Scene scene;
  std::vector<TreeInfo> trees;
  CameraRig rig;
  double reach = 0;  // m; rays are traced this far (beyond maxRange, for the noise)
};

// Throw ParamError naming the option when a value is out of range.
void validateCamera(const VirtualCamera& camera);
void validateSceneOptions(const OrchardSceneOptions& options);
OrchardWorld buildOrchardWorld(const OrchardSceneOptions& options);

// Random-stream ids derived from options.seed (one per independent task, so
// e.g. adding grass patches does not move the trees).
enum StreamId : std::uint64_t {
  kTerrainStream = 1,
  kGrassStream = 3,
  kObstacleStream = 4,
  kTraceStream = 5,
  kEffectsStream = 6,
  kColorStream = 7,
  kStereoVoxelStream = 8,  // the stereo pair's leaf and grass voxels (renderStereoOrchard)
  kStereoNoiseStream = 9,  // its images' sensor noise
  kRowStreamBase = 1000,      // + row index offset: the phase of each row
  kTreeStreamBase = 1000000,  // + (row, slot): the geometry of each tree
};

}  // namespace orchard::synth
