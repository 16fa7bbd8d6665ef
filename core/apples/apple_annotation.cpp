#include "apples/apple_annotation.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <vector>

namespace orchard::apples {
namespace {

// The median valid depth in the smallest window (from options.window up to
// options.maxWindow) that has any; NaN when none has.
double medianDepth(int width, int height, int u, int v, const AppleAtPixelOptions& o,
                   const std::function<double(int, int)>& depthAt) {
  std::vector<double> z;
  const int last = std::max(o.window, o.maxWindow);
  for (int half = std::max(0, o.window);; half = std::min(last, half + 3)) {
    z.clear();
    for (int y = std::max(0, v - half); y <= std::min(height - 1, v + half); ++y)
      for (int x = std::max(0, u - half); x <= std::min(width - 1, u + half); ++x) {
        const double d = depthAt(x, y);
        if (std::isfinite(d) && d > 0) z.push_back(d);
      }
    if (!z.empty() || half >= last) break;
  }
  if (z.empty()) return std::nan("");
  auto mid = z.begin() + static_cast<std::ptrdiff_t>(z.size() / 2);
  std::nth_element(z.begin(), mid, z.end());
  return *mid;
}

bool usable(const CameraIntrinsics& k, int width, int height, double u, double v, double diameter) {
  return std::isfinite(u) && std::isfinite(v) && std::abs(u) < 1e7 && std::abs(v) < 1e7 && std::isfinite(diameter) &&
         diameter > 0 && k.fx > 0 && k.fy > 0 &&
         std::isfinite(k.cx) && std::isfinite(k.cy) && std::lround(u) >= 0 && std::lround(v) >= 0 &&
         std::lround(u) < width && std::lround(v) < height;
}

std::optional<AppleTruth> fromDepth(const CameraIntrinsics& k, double u, double v, double z, double diameter) {
  if (!std::isfinite(z) || z <= 0) return std::nullopt;
  const Eigen::Vector3d ray = k.unproject(u, v, 1.0).cast<double>();  // z component 1
  AppleTruth a;
  a.centre = ray * z + ray.normalized() * (diameter / 2);
  a.centreKnown = true;
  a.diameter = diameter;
  a.visibility = AppleVisibility::Unknown;
  a.box = projectedDiscBox(a.centre, diameter, k);
  return a;
}

}  // namespace

std::optional<ImageBox> projectedDiscBox(const Eigen::Vector3d& centre, double diameter,
                                         const CameraIntrinsics& k) {
  if (!centre.allFinite() || centre.z() <= 0 || !(diameter > 0) || k.fx <= 0 || k.fy <= 0) return std::nullopt;
  const Eigen::Vector2d c = k.project(centre);
  const double ru = k.fx * diameter / 2 / centre.z(), rv = k.fy * diameter / 2 / centre.z();
  ImageBox b{c.x() - ru, c.y() - rv, c.x() + ru, c.y() + rv};
  if (k.width > 0 && k.height > 0) {
    b.u0 = std::clamp(b.u0, 0.0, k.width - 1.0), b.u1 = std::clamp(b.u1, 0.0, k.width - 1.0);
    b.v0 = std::clamp(b.v0, 0.0, k.height - 1.0), b.v1 = std::clamp(b.v1, 0.0, k.height - 1.0);
  }
  if (!(b.u0 < b.u1) || !(b.v0 < b.v1)) return std::nullopt;  // entirely outside the image
  return b;
}

std::optional<AppleTruth> appleAtPixel(const RgbdFrame& f, double u, double v, double diameter,
                                       const AppleAtPixelOptions& o) {
  const cv::Mat& d = f.depth;
  if (d.empty() || d.type() != CV_16UC1 || !usable(f.intrinsics, d.cols, d.rows, u, v, diameter)) return std::nullopt;
  const double unit = f.intrinsics.depthUnitM;
  if (!(unit > 0)) return std::nullopt;
  const double z = medianDepth(d.cols, d.rows, static_cast<int>(std::lround(u)), static_cast<int>(std::lround(v)), o,
                               [&](int x, int y) { return d.at<std::uint16_t>(y, x) * unit; });
  return fromDepth(f.intrinsics, u, v, z, diameter);
}

std::optional<AppleTruth> appleAtPixel(const PointCloud& c, const CameraIntrinsics& k, double u, double v,
                                       double diameter, const AppleAtPixelOptions& o) {
  if (!c.isOrganized() || c.width == 0 || static_cast<std::size_t>(c.width) * c.height != c.size()) return std::nullopt;
  const int w = static_cast<int>(c.width), h = static_cast<int>(c.height);
  if (!usable(k, w, h, u, v, diameter)) return std::nullopt;
  const double z = medianDepth(w, h, static_cast<int>(std::lround(u)), static_cast<int>(std::lround(v)), o, [&](int x, int y) {
    return static_cast<double>(c.points[static_cast<std::size_t>(y) * c.width + static_cast<std::size_t>(x)].z());
  });
  return fromDepth(k, u, v, z, diameter);
}

}  // namespace orchard::apples
