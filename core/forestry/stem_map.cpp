#include "forestry/stem_map.h"

#include <Eigen/Dense>
#include <algorithm>
#include <functional>
#include <cmath>
#include <cstdio>
#include <numeric>
#include <unordered_map>

#include "framework/errors.h"
#include "framework/rng.h"

namespace orchard::forestry {

namespace {

constexpr float kGroundBand = 0.15f;  // m above the cell's lowest points still ground

// The ground: per cell the median of its ground points, empty cells filled
// from their neighbours, read bilinearly between cell centres.
class GroundGrid {
 public:
  GroundGrid(const std::vector<Eigen::Vector3f>& pts, double cell) : cell_(cell) {
    x0_ = y0_ = 1e300;
    double x1 = -1e300, y1 = -1e300;
    for (const auto& p : pts) {
      x0_ = std::min(x0_, double(p.x()));
      y0_ = std::min(y0_, double(p.y()));
      x1 = std::max(x1, double(p.x()));
      y1 = std::max(y1, double(p.y()));
    }
    w_ = static_cast<int>((x1 - x0_) / cell_) + 1;
    h_ = static_cast<int>((y1 - y0_) / cell_) + 1;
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
      const auto end = std::upper_bound(v.begin(), v.end(), low + kGroundBand);
      const auto first = std::lower_bound(v.begin(), v.end(), low);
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

  double groundAt(double x, double y) const {
    const double fx = std::clamp((x - x0_) / cell_ - 0.5, 0.0, w_ - 1.0), fy = std::clamp((y - y0_) / cell_ - 0.5, 0.0, h_ - 1.0);
    const int c = std::min(static_cast<int>(fx), w_ - 1), r = std::min(static_cast<int>(fy), h_ - 1);
    const int c1 = std::min(c + 1, w_ - 1), r1 = std::min(r + 1, h_ - 1);
    const double ax = fx - c, ay = fy - r;
    return (1 - ay) * ((1 - ax) * at(c, r) + ax * at(c1, r)) + ay * ((1 - ax) * at(c, r1) + ax * at(c1, r1));
  }

 private:
  bool inside(int c, int r) const { return c >= 0 && r >= 0 && c < w_ && r < h_; }
  float at(int c, int r) const { return height_[static_cast<std::size_t>(r) * w_ + c]; }
  std::size_t index(double x, double y) const {
    const int c = std::clamp(static_cast<int>((x - x0_) / cell_), 0, w_ - 1);
    const int r = std::clamp(static_cast<int>((y - y0_) / cell_), 0, h_ - 1);
    return static_cast<std::size_t>(r) * w_ + c;
  }

  double cell_, x0_, y0_;
  int w_ = 1, h_ = 1;
  std::vector<float> height_;
};

struct Circle {
  double x = 0, y = 0, r = 0;
};

// Least squares (Kasa): x^2 + y^2 + D x + E y + F = 0.
bool fitCircle(const std::vector<Eigen::Vector2d>& p, Circle& out) {
  if (p.size() < 3) return false;
  Eigen::Matrix3d A = Eigen::Matrix3d::Zero();
  Eigen::Vector3d b = Eigen::Vector3d::Zero();
  for (const auto& q : p) {
    const Eigen::Vector3d row(q.x(), q.y(), 1);
    A += row * row.transpose();
    b -= row * q.squaredNorm();
  }
  const Eigen::Vector3d s = A.ldlt().solve(b);
  if (!s.allFinite()) return false;
  out.x = -s[0] / 2;
  out.y = -s[1] / 2;
  const double r2 = out.x * out.x + out.y * out.y - s[2];
  if (!(r2 > 0)) return false;
  out.r = std::sqrt(r2);
  return true;
}

// 2D clusters of the slice: points on a grid of `gap` cells, 8-connected.
std::vector<std::vector<int>> clusters(const std::vector<Eigen::Vector2d>& p, double gap) {
  std::unordered_map<long long, std::vector<int>> cells;
  const auto key = [](long long c, long long r) { return c * 4000037LL + r; };
  for (int i = 0; i < static_cast<int>(p.size()); ++i)
    cells[key(static_cast<long long>(std::floor(p[i].x() / gap)), static_cast<long long>(std::floor(p[i].y() / gap)))].push_back(i);
  std::unordered_map<long long, long long> parent;
  for (const auto& [k, v] : cells) parent[k] = k;
  std::function<long long(long long)> find = [&](long long k) {
    while (parent[k] != k) k = parent[k] = parent[parent[k]];
    return k;
  };
  for (const auto& [k, v] : cells) {
    const Eigen::Vector2d& q = p[static_cast<std::size_t>(v.front())];
    const long long c = static_cast<long long>(std::floor(q.x() / gap)), r = static_cast<long long>(std::floor(q.y() / gap));
    for (long long dc = -1; dc <= 1; ++dc)
      for (long long dr = -1; dr <= 1; ++dr) {
        const auto n = cells.find(key(c + dc, r + dr));
        if (n != cells.end()) parent[find(k)] = find(n->first);
      }
  }
  std::unordered_map<long long, std::vector<int>> groups;
  for (const auto& [k, v] : cells) {
    auto& g = groups[find(k)];
    g.insert(g.end(), v.begin(), v.end());
  }
  std::vector<std::vector<int>> out;
  for (auto& [k, g] : groups) {
    std::sort(g.begin(), g.end());
    out.push_back(std::move(g));
  }
  std::sort(out.begin(), out.end());  // deterministic whatever the hash order
  return out;
}

}  // namespace

StemMap mapStems(const PointCloud& scan, const StemMapOptions& o) {
  if (!(o.groundCell > 0) || !(o.sliceHigh > o.sliceLow) || !(o.clusterGap > 0) || o.minPoints < 3 ||
      !(o.maxDiameter > o.minDiameter) || !(o.circleBand > 0))
    throw Error("stem map: options out of range");
  std::vector<Eigen::Vector3f> pts;
  for (const auto& p : scan.points)
    if (p.allFinite()) pts.push_back(p);
  if (pts.size() < 100) throw Error(scan.source + ": stem map: fewer than 100 points");
  const GroundGrid ground(pts, o.groundCell);

  StemMap map;
  std::vector<Eigen::Vector2d> slice;
  for (const auto& p : pts) {
    const double h = p.z() - ground.groundAt(p.x(), p.y());
    if (h >= o.sliceLow && h <= o.sliceHigh) slice.emplace_back(p.x(), p.y());
  }
  map.slicePoints = slice.size();
  Rng rng = Rng::stream(o.seed, 0x57E4);
  for (const std::vector<int>& c : clusters(slice, o.clusterGap)) {
    if (static_cast<int>(c.size()) < o.minPoints) continue;
    ++map.sections;
    std::vector<Eigen::Vector2d> sec;
    for (int i : c) sec.push_back(slice[static_cast<std::size_t>(i)]);
    // RANSAC over 3-point circles (a branch or a shrub beside the stem does
    // not pull the circle), then least squares on the inliers.
    Circle best;
    std::size_t bestIn = 0;
    for (int it = 0; it < 300; ++it) {
      std::vector<Eigen::Vector2d> three;
      for (int k = 0; k < 3; ++k) three.push_back(sec[rng.next() % sec.size()]);
      Circle cand;
      if (!fitCircle(three, cand) || 2 * cand.r < o.minDiameter || 2 * cand.r > o.maxDiameter) continue;
      std::size_t in = 0;
      for (const auto& q : sec) in += std::abs(std::hypot(q.x() - cand.x, q.y() - cand.y) - cand.r) <= o.circleBand;
      if (in > bestIn) bestIn = in, best = cand;
    }
    std::vector<Eigen::Vector2d> inliers;
    for (const auto& q : sec)
      if (bestIn && std::abs(std::hypot(q.x() - best.x, q.y() - best.y) - best.r) <= o.circleBand) inliers.push_back(q);
    Circle fit;
    if (inliers.size() < static_cast<std::size_t>(o.minPoints) || !fitCircle(inliers, fit) ||
        2 * fit.r < o.minDiameter || 2 * fit.r > o.maxDiameter ||
        static_cast<double>(inliers.size()) < o.minInlierShare * static_cast<double>(sec.size())) {
      ++map.rejected;
      continue;
    }
    int octant[8] = {};
    double sq = 0;
    for (const auto& q : inliers) {
      const double a = std::atan2(q.y() - fit.y, q.x() - fit.x) + M_PI;
      ++octant[std::min(7, static_cast<int>(a / (M_PI / 4)))];
      const double d = std::hypot(q.x() - fit.x, q.y() - fit.y) - fit.r;
      sq += d * d;
    }
    Stem s;
    s.octants = static_cast<int>(std::count_if(std::begin(octant), std::end(octant), [](int n) { return n > 0; }));
    if (s.octants < o.minArcOctants) {
      ++map.rejected;
      continue;
    }
    s.x = fit.x;
    s.y = fit.y;
    s.diameter = 2 * fit.r;
    s.z = ground.groundAt(fit.x, fit.y);
    s.points = static_cast<int>(sec.size());
    s.rms = std::sqrt(sq / static_cast<double>(inliers.size()));
    map.stems.push_back(s);
  }
  return map;
}

FrameTruth stemMapTruth(const StemMap& map, const std::string& scanName, const StemMapOptions& o) {
  FrameTruth t;
  char text[256];
  std::snprintf(text, sizeof text,
                "stem map of %s: ground grid %.2f m, slice %.2f-%.2f m above it, sections %.2f m apart, circle band %.3f m",
                scanName.c_str(), o.groundCell, o.sliceLow, o.sliceHigh, o.clusterGap, o.circleBand);
  t.source = text;
  for (const Stem& s : map.stems) t.trunks.push_back({s.x, s.y, s.diameter, true});
  return t;
}

}  // namespace orchard::forestry
