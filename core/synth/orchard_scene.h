#pragma once
// Synthetic orchards with exact ground truth, seen by a virtual stereo camera.
// No public stereo orchard data with trunk positions exists, so tests, the demo
// and the benchmarks use these scenes. They are meant to be as hard as real
// data: the camera's pixel footprint on the ground grows with range (far ground
// is sparse), low canopies hide ground, stereo noise grows with the square of
// range and dropouts are more frequent far away.
#include <cstdint>
#include <string>
#include <vector>

#include "eval/trunk_truth.h"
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

// Names: plum-winter, plum-spring, walnut-spring, almond-spring, plum-v-winter.
OrchardLayout orchardLayout(const std::string& name);  // throws Error for unknown names
std::vector<std::string> orchardLayoutNames();

// A pinhole camera that returns one 3D point per pixel (organized cloud).
struct VirtualCamera {
  int width = 1280;
  int height = 720;
  double hfovDeg = 90;       // horizontal field of view
  double maxRange = 20;      // m; farther hits give no point
  double noiseCoeff = 0.004; // depth sigma = noiseCoeff * range^2 (m), along the ray
  double dropoutNear = 0.01; // probability a pixel has no point at range 0...
  double dropoutFar = 0.25;  // ...rising linearly to this at maxRange
  bool opticalFrame = false; // output in camera-optical axes (x right, y down, z forward)
};

struct OrchardSceneOptions {
  OrchardLayout layout = orchardLayout("plum-winter");
  std::uint64_t seed = 1;
  int rows = 4;               // rows of trees (the camera drives between the middle two)
  int treesPerRow = 12;
  double slopeDeg = 2;        // ground slope along x
  double roughness = 0.03;    // m, std of ground height bumps
  int grassPatches = 6;       // patches of tall grass (0.2-0.5 m)
  int obstacles = 3;          // non-tree obstacles (crates, rocks, a post)
  double cameraHeight = 1.0;  // m above ground
  double cameraPitchDeg = 10; // downward pitch
  double cameraYawDeg = 0;    // heading relative to the rows
  double cameraLateral = 0;   // m from the centre line between the middle rows
  VirtualCamera camera;
};

struct SyntheticFrame {
  PointCloud cloud;        // sensor body frame (x forward, y left, z up) or optical
  TrunkGroundTruth truth;  // ground frame, with visibility from the camera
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
PointCloud reobserveCloud(const PointCloud& world, const SensorPose& pose,
                          const VirtualCamera& camera, std::uint64_t seed);

}  // namespace orchard
