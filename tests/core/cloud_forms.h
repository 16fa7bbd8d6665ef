#pragma once
// Other forms of one cloud, as a user's tools write them: the same points in
// another order, only the valid ones (a pass-through filter, a LAS export),
// or one point per occupied voxel (pcl::VoxelGrid: the centroid of each cube,
// in the order of the cubes' indices). None keeps the image grid.
#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <map>
#include <random>
#include <tuple>

#include "framework/cloud.h"

namespace orchard::test {

inline PointCloud finitePoints(const PointCloud& in) {
  PointCloud out;
  for (const auto& p : in.points)
    if (p.allFinite()) out.points.push_back(p);
  out.setUnorganized();
  return out;
}

// keepMissing: the NaNs stay among the points (a cloud shuffled as written).
inline PointCloud shuffledPoints(const PointCloud& in, std::uint64_t seed, bool keepMissing) {
  PointCloud out = keepMissing ? in : finitePoints(in);
  out.rgb.clear();
  out.intensity.clear();
  std::mt19937_64 rng(seed);
  std::shuffle(out.points.begin(), out.points.end(), rng);
  out.setUnorganized();
  return out;
}

inline PointCloud voxelAveraged(const PointCloud& in, double leaf) {
  std::map<std::tuple<long, long, long>, std::pair<Eigen::Vector3d, int>> cells;
  for (const auto& p : in.points) {
    if (!p.allFinite()) continue;
    auto [it, added] = cells.try_emplace({std::lround(std::floor(p.x() / leaf)), std::lround(std::floor(p.y() / leaf)),
                                          std::lround(std::floor(p.z() / leaf))},
                                         Eigen::Vector3d::Zero(), 0);
    it->second.first += p.cast<double>();
    ++it->second.second;
  }
  PointCloud out;
  for (const auto& [key, c] : cells) out.points.push_back((c.first / c.second).cast<float>());
  out.setUnorganized();
  return out;
}

}  // namespace orchard::test
