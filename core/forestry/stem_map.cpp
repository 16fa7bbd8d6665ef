#include "forestry/stem_map.h"

#include <Eigen/Dense>
#include <algorithm>
#include <functional>
#include <cmath>
#include <cstdio>
#include <numeric>
#include <unordered_map>

#include "forestry/ground_grid.h"
#include "framework/errors.h"
#include "framework/rng.h"

namespace orchard::forestry {

namespace {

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
  const GroundGrid ground(pts, o.groundCell);  // throws on no points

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
    // A side counts with a few points on it: one stray inlier across the
    // boundary of a half-scanned stem is not bark seen from there.
    const int enough = std::max(2, static_cast<int>(inliers.size() / 50));
    s.octants = static_cast<int>(std::count_if(std::begin(octant), std::end(octant), [&](int n) { return n >= enough; }));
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
