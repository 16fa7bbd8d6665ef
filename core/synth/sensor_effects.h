#pragma once
// What turns ideal ranges into stereo-like data (internal to core/synth): the
// pinhole model, flying pixels at depth jumps, range-squared depth noise (part
// white, part smooth across the image, as block-matching stereo gives), dropouts
// rising with range, textureless blob holes, and the max-range cut. Shared by
// renderOrchard and reobserveCloud so both sensors behave the same.
#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "framework/cloud.h"
#include "synth/orchard_scene.h"

namespace orchard::synth {

struct Pinhole {
  double fx = 1, fy = 1, cx = 0, cy = 0;
  int width = 0, height = 0;
  // Square pixels: the vertical field of view follows from the aspect ratio.
  static Pinhole of(const VirtualCamera& camera);
  // Unit ray through the centre of pixel (u, v), in the sensor body frame.
  Eigen::Vector3d rayBody(int u, int v) const;
  // The ray through image position (x, y) (pixel centres at +0.5), scaled so
  // that its depth (body x) is 1.
  Eigen::Vector3d rayAt(double x, double y) const { return {1, -(x - cx) / fx, -(y - cy) / fy}; }
};

// The unit ray at an azimuth (positive to the left of forward) and an
// elevation, degrees, in the sensor body frame: a spinning LiDAR's.
Eigen::Vector3d azimuthElevationRay(double azimuthDeg, double elevationDeg);

// The rays of a virtual sensor, pinhole or spinning (VirtualCamera::spinning).
struct SensorRays {
  Pinhole pinhole;       // for a pinhole camera
  bool spinning = false;
  double azimuthTopDeg = 0, azimuthStepDeg = 0;  // column u's azimuth: top - (u + 0.5) step
  double beamTopDeg = 0, beamStepDeg = 0;        // row v's elevation: top - v step
  int width = 0, height = 0;
  static SensorRays of(const VirtualCamera& camera);
  // Unit ray of pixel (u, v), in the sensor body frame.
  Eigen::Vector3d rayBody(int u, int v) const;
  // The angle between vertically neighbouring rays (rad).
  double rowAngle() const;
};

// Body (x forward, y left, z up) <-> optical (x right, y down, z forward).
inline Eigen::Vector3f bodyToOptical(const Eigen::Vector3f& b) { return {-b.y(), -b.z(), b.x()}; }
inline Eigen::Vector3d bodyToOptical(const Eigen::Vector3d& b) { return {-b.y(), -b.z(), b.x()}; }
// Rotation taking optical coordinates to body coordinates.
Eigen::Matrix3d opticalToBodyRotation();

struct RangeImage {
  int width = 0, height = 0;
  std::vector<float> range;          // m along dir; NaN = no return
  std::vector<Eigen::Vector3f> dir;  // unit direction per pixel, sensor body frame
  void resize(int w, int h);
};

// Applies the camera's artefacts in place, deterministically from seed. Pixels
// that end up beyond maxRange (after noise) or dropped become NaN.
void applyStereoEffects(RangeImage& image, const VirtualCamera& camera, std::uint64_t seed);

// Organized width x height cloud, body or optical frame per camera.opticalFrame.
PointCloud rangeImageToCloud(const RangeImage& image, bool opticalFrame);

}  // namespace orchard::synth
