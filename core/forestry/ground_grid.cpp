#include "forestry/ground_grid.h"

#include <algorithm>
#include <cmath>

#include "framework/errors.h"

namespace orchard::forestry {

namespace {
constexpr float kGroundBand = 0.15f;  // m above the cell's lowest points still ground

std::vector<Eigen::Vector3f> finitePoints(const PointCloud& c) {
  std::vector<Eigen::Vector3f> out;
  for (const auto& p : c.points)
    if (p.allFinite()) out.push_back(p);
  return out;
}
}  // namespace

GroundGrid::GroundGrid(const std::vector<Eigen::Vector3f>& points, double cell) : cell_(cell) { build(points); }
GroundGrid::GroundGrid(const PointCloud& cloud, double cell) : cell_(cell) { build(finitePoints(cloud)); }

void GroundGrid::build(const std::vector<Eigen::Vector3f>& pts) {
  if (!(cell_ > 0)) throw Error("ground grid: the cell must be positive");
  if (pts.empty()) throw Error("ground grid: no points");
  x0_ = y0_ = 1e300;
  x1_ = y1_ = -1e300;
  for (const auto& p : pts) {
    x0_ = std::min(x0_, double(p.x()));
    y0_ = std::min(y0_, double(p.y()));
    x1_ = std::max(x1_, double(p.x()));
    y1_ = std::max(y1_, double(p.y()));
  }
  w_ = static_cast<int>((x1_ - x0_) / cell_) + 1;
  h_ = static_cast<int>((y1_ - y0_) / cell_) + 1;
  std::vector<std::vector<float>> z(static_cast<std::size_t>(w_) * h_);
  for (const auto& p : pts) z[index(p.x(), p.y())].push_back(p.z());
  height_.assign(z.size(), std::nanf(""));
  for (std::size_t i = 0; i < z.size(); ++i) {
    if (z[i].empty()) continue;
    // The ground points: those within kGroundBand of the cell's 2nd
    // percentile (noise below it, stems and shrubs above); their median is
    // the ground at the cell's middle even on a slope, where a low
    // percentile would be its downhill edge.
    std::vector<float>& v = z[i];
    std::sort(v.begin(), v.end());
    const float low = v[v.size() / 50];
    const auto first = std::lower_bound(v.begin(), v.end(), low);
    const auto end = std::upper_bound(v.begin(), v.end(), low + kGroundBand);
    height_[i] = *(first + (end - first) / 2);
  }
  // Fill holes (under a dense crown, outside the scan) from known neighbours.
  for (bool changed = true; changed;) {
    changed = false;
    std::vector<float> next = height_;
    for (int r = 0; r < h_; ++r)
      for (int c = 0; c < w_; ++c) {
        if (!std::isnan(at(c, r))) continue;
        double sum = 0;
        int n = 0;
        for (int dr = -1; dr <= 1; ++dr)
          for (int dc = -1; dc <= 1; ++dc)
            if (inside(c + dc, r + dr) && !std::isnan(at(c + dc, r + dr))) sum += at(c + dc, r + dr), ++n;
        if (n) {
          next[static_cast<std::size_t>(r) * w_ + c] = static_cast<float>(sum / n);
          changed = true;
        }
      }
    height_.swap(next);
  }
}

std::size_t GroundGrid::index(double x, double y) const {
  const int c = std::clamp(static_cast<int>((x - x0_) / cell_), 0, w_ - 1);
  const int r = std::clamp(static_cast<int>((y - y0_) / cell_), 0, h_ - 1);
  return static_cast<std::size_t>(r) * w_ + c;
}

double GroundGrid::groundAt(double x, double y) const {
  const double fx = std::clamp((x - x0_) / cell_ - 0.5, 0.0, w_ - 1.0), fy = std::clamp((y - y0_) / cell_ - 0.5, 0.0, h_ - 1.0);
  const int c = std::min(static_cast<int>(fx), w_ - 1), r = std::min(static_cast<int>(fy), h_ - 1);
  const int c1 = std::min(c + 1, w_ - 1), r1 = std::min(r + 1, h_ - 1);
  const double ax = fx - c, ay = fy - r;
  return (1 - ay) * ((1 - ax) * at(c, r) + ax * at(c1, r)) + ay * ((1 - ax) * at(c, r1) + ax * at(c1, r1));
}

double GroundGrid::distanceOutside(double x, double y) const {
  const double dx = std::max({x0_ - x, 0.0, x - x1_}), dy = std::max({y0_ - y, 0.0, y - y1_});
  return std::hypot(dx, dy);
}

}  // namespace orchard::forestry
