#pragma once
// The ground under a scan, as a height grid: per cell the median of its
// ground points (those within 15 cm of the cell's lowest), empty cells
// filled from their neighbours, read bilinearly between cell centres and
// held constant beyond the scan's edge. What the stem map normalises
// heights with, and where a virtual sensor stands above.
#include <Eigen/Core>
#include <vector>

#include "framework/cloud.h"

namespace orchard::forestry {

class GroundGrid {
 public:
  // Throws orchard::Error without finite points or with a cell <= 0.
  GroundGrid(const std::vector<Eigen::Vector3f>& points, double cell = 1.0);
  explicit GroundGrid(const PointCloud& cloud, double cell = 1.0);

  double groundAt(double x, double y) const;
  // The horizontal distance from (x, y) to the scan's bounding box (0 inside).
  double distanceOutside(double x, double y) const;

 private:
  void build(const std::vector<Eigen::Vector3f>& points);
  bool inside(int c, int r) const { return c >= 0 && r >= 0 && c < w_ && r < h_; }
  float at(int c, int r) const { return height_[static_cast<std::size_t>(r) * w_ + c]; }
  std::size_t index(double x, double y) const;

  double cell_, x0_ = 0, y0_ = 0, x1_ = 0, y1_ = 0;
  int w_ = 1, h_ = 1;
  std::vector<float> height_;
};

}  // namespace orchard::forestry
