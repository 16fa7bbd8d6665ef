#pragma once
// Local surface estimates for re-observing a point cloud (internal to
// core/synth): each point becomes a surfel, a small disc with a radius (the
// local point spacing) and, where the neighbourhood is flat enough, a normal.
// Splatting oriented discs instead of camera-facing ones keeps a surface seen
// at grazing incidence (far ground) from hiding its own points behind its
// splats, so the visibility tolerance can stay below a trunk's diameter.
#include <Eigen/Core>
#include <vector>

namespace orchard::synth {

struct Surfels {
  std::vector<float> spacing;           // per point, m: areal spacing (sqrt of the area per point)
  std::vector<Eigen::Vector3f> normal;  // per point, unit; zero where not a surface
  double medianSpacing = 0;             // the cloud's typical spacing; per-point values are
                                        // clamped to 0.2-4 times it
};

// From a sparse voxel grid: per cell, the points of its 3x3x3 block give a
// density (hence spacing) and a covariance (hence a normal, if flat). pts in
// any frame: spacing and normals are rotation invariant.
Surfels estimateSurfels(const std::vector<Eigen::Vector3d>& pts);

}  // namespace orchard::synth
