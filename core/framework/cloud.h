#pragma once
// The point cloud every pipeline consumes. A plain structure of arrays (not a PCL
// template) so headers stay light and stages can stream over coordinates.
#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

namespace orchard {

struct PointCloud {
  std::vector<Eigen::Vector3f> points;  // metres; NaN marks a missing point
  std::vector<std::uint32_t> rgb;       // 0xRRGGBB per point, or empty
  std::vector<float> intensity;         // per point, or empty
  std::uint32_t width = 0;              // organized clouds: image width
  std::uint32_t height = 1;             // organized clouds: image height (> 1)
  std::string source;                   // file the cloud came from, for messages

  std::size_t size() const { return points.size(); }
  bool empty() const { return points.empty(); }
  bool hasColor() const { return !rgb.empty(); }
  bool hasIntensity() const { return !intensity.empty(); }
  bool isOrganized() const { return height > 1; }
  // Number of points with finite coordinates.
  std::size_t countFinite() const;
  // Width/height for an unorganized cloud of the current size.
  void setUnorganized() {
    width = static_cast<std::uint32_t>(points.size());
    height = 1;
  }
};

}  // namespace orchard
