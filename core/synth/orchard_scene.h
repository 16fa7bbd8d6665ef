#pragma once
// Synthetic orchards with exact ground truth, seen by a virtual stereo camera.
// No public stereo orchard data with trunk positions exists, so tests, the demo
// and the benchmarks use these scenes. They are meant to be as hard as real
// data: the camera's pixel footprint on the ground grows with range (far ground
// is sparse), low canopies hide ground, stereo noise grows with the square of
// range and dropouts are more frequent far away.
#include <Eigen/Geometry>
#include <cstdint>
#include <string>
#include <vector>

#include "annotation/frame_truth.h"
#include "framework/cloud.h"

namespace orchard {

// Orchard layout presets from Table I of the paper (plum, walnut, almond) and
// seasons: winter = bare branches, spring = leafy canopy.
struct OrchardLayout {
  std::string name;            // e.g. "plum-winter"
  double rowWidth = 5;         // m between rows
  double treeSpacing = 3;      // m between trees in a row
  double trunkDiameter = 0.5;  // m (each tree varies +-15 %)
  double trunkHeight = 0.9;    // m up to the first fork
  bool leafy = false;          // spring canopy vs winter bare branches
  bool vShaped = false;        // two main leaders from the fork
  double canopyRadius = 1.6;   // m
  double canopyBottom = 1.0;   // m above ground (low canopies hide ground)
};

// Names: plum-winter, plum-spring, walnut-spring, almond-spring, plum-v-winter,
// walnut-winter, almond-winter. Any "<plum|walnut|almond>[-v]-<winter|spring>"
// is accepted (e.g. walnut-v-spring); orchardLayoutNames() lists the seven above.
// Winter layouts set canopyBottom to the lowest branch (trunkHeight + 0.1 m).
OrchardLayout orchardLayout(const std::string& name);  // throws Error for unknown names
std::vector<std::string> orchardLayoutNames();

// A range sensor that returns one 3D point per pixel (organized cloud): a
// pinhole camera, or a spinning LiDAR whose rows are its beams and whose
// columns are its azimuth steps.
struct VirtualCamera {
  int width = 1280;
  int height = 720;
  double hfovDeg = 90;       // horizontal field of view (a spinning LiDAR: up to 360)
  // A spinning LiDAR instead of a pinhole: `height` beams spread evenly from
  // beamHighDeg (row 0) down to beamLowDeg, and `width` azimuth steps over
  // hfovDeg centred on straight ahead, column 0 at the left end (behind the
  // sensor for a full turn), as a camera's column 0 is its left edge.
  bool spinning = false;
  double beamLowDeg = -15, beamHighDeg = 15;
  double noiseFloor = 0;     // m; a range-independent depth sigma (a LiDAR's), added in quadrature
  double maxRange = 20;      // m; farther hits give no point
  double noiseCoeff = 0.004; // depth sigma = noiseCoeff * range^2 (m), along the ray
  double dropoutNear = 0.01; // probability a pixel has no point at range 0...
  double dropoutFar = 0.25;  // ...rising linearly to this at maxRange
  bool opticalFrame = false; // output in camera-optical axes (x right, y down, z forward)
  // Stereo artefacts beyond white noise. Set all of these and the three above to
  // 0 for an ideal range camera.
  int dropoutBlobs = 5;          // textureless patches per frame (elliptic holes, 1-3.5 % of width)
  double flyingPixels = 0.3;     // fraction of pixels at a depth jump given an in-between depth
  double correlatedNoise = 0.5;  // share of the noise variance that is smooth across the image
};

struct OrchardSceneOptions {
  OrchardLayout layout = orchardLayout("plum-winter");
  std::uint64_t seed = 1;
  int rows = 4;               // rows of trees (the camera drives between the middle two)
  int treesPerRow = 12;
  double slopeDeg = 2;        // ground slope along x
  double roughness = 0.03;    // m, std of ground height bumps
  int grassPatches = 6;       // patches of tall grass (0.2-0.5 m)
  int obstacles = 3;          // non-tree obstacles: the first is a bin, then crates and rocks
  double cameraHeight = 1.0;  // m above ground
  double cameraPitchDeg = 10; // downward pitch
  double cameraYawDeg = 0;    // heading relative to the rows
  double cameraLateral = 0;   // m from the centre line between the middle rows
  VirtualCamera camera;
  // Adds rows on both sides and trees ahead/behind so that trees fill the field
  // of view out to maxRange whatever the yaw (rows/treesPerRow are then minimums).
  bool extendRows = true;
  int minVisiblePixels = 25;  // trunk pixels (below the canopy) for truth "visible"...
  // ...or, for a spinning LiDAR, returns: its 0.2 x 2 degree cells are ~80 times
  // a 720p camera pixel, and 4 returns (two beams, two steps) place a trunk.
  int minVisibleReturns = 4;
};

// What each pixel's ray hit (SyntheticFrame::labels), also for dropped pixels.
enum class SynthLabel : std::uint8_t { None = 0, Ground, Trunk, Branch, Foliage, Grass, Obstacle };

struct SyntheticFrame {
  PointCloud cloud;        // sensor body frame (x forward, y left, z up) or optical
  FrameTruth truth;  // ground frame, with visibility from the camera
  // Maps cloud coordinates (body or optical, as output) into the ground frame.
  Eigen::Isometry3d sensorToGround = Eigen::Isometry3d::Identity();
  std::vector<std::uint8_t> labels;  // per pixel, a SynthLabel; same layout as cloud
  std::vector<int> trunkPixels;      // per truth trunk: pixels hitting it below the canopy
};

// Deterministic: the same options (including seed) give the same frame.
SyntheticFrame renderOrchard(const OrchardSceneOptions& options);

// A virtual sensor that re-observes a loaded cloud (e.g. a terrestrial laser
// scan) from a pose, keeping only the points it can see: each point is splatted
// into a depth buffer with a footprint that grows with its spacing, and only the
// nearest surface per pixel survives, so trunks cast shadows.
struct SensorPose {
  double x = 0, y = 0, z = 0;      // position in the cloud's frame (m)
  double yawDeg = 0, pitchDeg = 0; // heading about z, downward pitch
};
// The result is ORGANIZED (camera width x height, NaN where nothing is seen):
// each pixel keeps the nearest visible world point whose centre projects into it,
// so far surfaces thin out to camera density; near surfaces sparser than the
// pixels stay as sparse as the input. rgb/intensity follow the chosen points.
// Frame: sensor body frame (x forward, y left, z up at the pose), or optical.
PointCloud reobserveCloud(const PointCloud& world, const SensorPose& pose,
                          const VirtualCamera& camera, std::uint64_t seed);
// The body (or optical) -> world transform of a pose, for mapping results back.
Eigen::Isometry3d sensorToWorld(const SensorPose& pose, bool opticalFrame);

}  // namespace orchard
