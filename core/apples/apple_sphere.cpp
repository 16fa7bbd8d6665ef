#include "apples/apple_sphere.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <tuple>

#include "framework/simd_clones.h"

namespace orchard::apples {

const ParamBindings<SphereFitParams>& SphereFitParams::bindings() {
  const SphereFitParams s;
  static const auto bindings = ParamBindings<SphereFitParams>()
      .add(&SphereFitParams::seed, ParamSpec::integer("seed", "Seed", static_cast<long long>(s.seed), 0, 2147483647, "",
                         "Seed of the RANSAC samples: the same input, parameters and seed give the same apples."))
      .add(&SphereFitParams::iterations, ParamSpec::integer("ransac_iterations", "N - RANSAC iterations", s.iterations, 1, 100000, "",
                         "Sphere hypotheses tried per cluster (paper: 100)."))
      .add(&SphereFitParams::threshold, ParamSpec::real("ransac_threshold", "t - RANSAC inlier threshold", s.threshold, 0.0001, 0.02, 0.0001, "m",
                      "A point is an inlier when its distance to the sphere is below t (paper: 1 mm)."))
      .add(&SphereFitParams::refine, ParamSpec::boolean("sphere_refine", "Re-estimate on the inliers", s.refine,
                         "Refit the best sphere to its inliers by least squares (the paper's RANSAC step 5)."));
  return bindings;
}

const ParamBindings<MergeParams>& MergeParams::bindings() {
  const MergeParams m;
  static const auto bindings = ParamBindings<MergeParams>()
      .add(&MergeParams::margin, ParamSpec::real("merge_margin", "Merge margin", m.margin, -0.05, 0.1, 0.001, "m",
                      "Two clusters are one apple when r_i + r_j - |c_i - c_j| exceeds this (paper: 0). Spheres of "
                      "touching fruit overlap by 0 up to the fit's noise; those of two pieces of one fruit by "
                      "about a diameter."))
      .add(&MergeParams::mergeSplitPieces, ParamSpec::boolean("merge_split_pieces", "Merge pieces of a split cluster", m.mergeSplitPieces,
                         "Also apply the overlap rule to pieces the Hough transform separated (off: they are "
                         "touching fruits, whose spheres touch too)."));
  return bindings;
}

namespace {

struct Model {
  Eigen::Vector3d c;
  double r;
};

bool sphereThrough(const Eigen::Vector3f* q[4], Model& m) {
  const Eigen::Vector3d p0 = q[0]->cast<double>();
  Eigen::Matrix3d A;
  Eigen::Vector3d b;
  for (int k = 1; k < 4; ++k) {
    const Eigen::Vector3d pk = q[k]->cast<double>();
    A.row(k - 1) = 2.0 * (pk - p0).transpose();
    b(k - 1) = pk.squaredNorm() - p0.squaredNorm();
  }
  // Near-coplanar samples give spheres of any size: refuse a poorly conditioned system.
  const double scale = A.rowwise().norm().prod();
  const double det = A.determinant();
  if (!(std::fabs(det) > 1e-6 * scale)) return false;
  m.c = A.partialPivLu().solve(b);
  m.r = (p0 - m.c).norm();
  return std::isfinite(m.r);
}

// The cluster's points as three arrays: the inlier count, once per RANSAC
// hypothesis over every point, then runs 4 (8 with AVX2) points an instruction.
struct Points {
  std::vector<float> x, y, z;
  explicit Points(const std::vector<Eigen::Vector3f>& pts) {
    for (const auto& p : pts) x.push_back(p.x()), y.push_back(p.y()), z.push_back(p.z());
  }
};

// | |p - c| - r | < t, as (p - c).norm() rounds it: ((dx^2 + dy^2) + dz^2),
// then a correctly rounded square root, so the counts are Eigen's to the bit.
ORCHARD_AVX2_CLONES
int countOn(const float* xs, const float* ys, const float* zs, std::size_t n, float cx, float cy, float cz, float r,
            float t) {
  int count = 0;
#pragma omp simd reduction(+ : count)
  for (std::size_t i = 0; i < n; ++i) {
    const float dx = xs[i] - cx, dy = ys[i] - cy, dz = zs[i] - cz;
    count += std::fabs(std::sqrt(dx * dx + dy * dy + dz * dz) - r) < t ? 1 : 0;
  }
  return count;
}

int countInliers(const Points& pts, const Model& m, float t) {
  const Eigen::Vector3f c = m.c.cast<float>();
  return countOn(pts.x.data(), pts.y.data(), pts.z.data(), pts.x.size(), c.x(), c.y(), c.z(), static_cast<float>(m.r), t);
}

bool plausible(const Model& m, const SphereFitParams& p, double meanZ) {
  return m.r >= p.radiusMin && m.r <= p.radiusMax && m.c.z() > meanZ;
}

// Gauss-Newton on the geometric residuals |p - c| - r.
Model refineGeometric(const std::vector<Eigen::Vector3f>& pts, const Model& start, float t) {
  std::vector<Eigen::Vector3d> in;
  const Eigen::Vector3f c0 = start.c.cast<float>();
  for (const auto& p : pts)
    if (std::fabs((p - c0).norm() - static_cast<float>(start.r)) < t) in.push_back(p.cast<double>());
  Model m = start;
  if (in.size() < 4) return m;
  for (int it = 0; it < 10; ++it) {
    Eigen::Matrix4d JtJ = Eigen::Matrix4d::Zero();
    Eigen::Vector4d Jte = Eigen::Vector4d::Zero();
    for (const auto& p : in) {
      const Eigen::Vector3d d = p - m.c;
      const double len = d.norm();
      if (len < 1e-12) continue;
      Eigen::Vector4d J;
      J << -d / len, -1.0;
      const double e = len - m.r;
      JtJ += J * J.transpose();
      Jte += J * e;
    }
    const Eigen::Vector4d step = JtJ.ldlt().solve(-Jte);
    if (!step.allFinite()) break;
    m.c += step.head<3>();
    m.r += step(3);
    if (step.norm() < 1e-7) break;
  }
  return m;
}

}  // namespace

Sphere fitSphereRansac(const PointCloud& cloud, const IndexList& indices, const SphereFitParams& p, Rng& rng) {
  Sphere out;
  out.points = static_cast<int>(indices.size());
  if (indices.size() < 4) return out;
  std::vector<Eigen::Vector3f> pts;
  pts.reserve(indices.size());
  double meanZ = 0;
  for (std::uint32_t i : indices) {
    pts.push_back(cloud.points[i]);
    meanZ += cloud.points[i].z();
  }
  meanZ /= static_cast<double>(pts.size());
  const auto n = static_cast<std::uint32_t>(pts.size());
  const float t = static_cast<float>(p.threshold);
  const Points soa(pts);
  Model best{};
  int bestCount = -1;
  for (int it = 0; it < p.iterations; ++it) {
    std::uint32_t s[4];
    for (int k = 0; k < 4; ++k) {
      bool fresh;
      do {
        s[k] = rng.below(n);
        fresh = std::find(s, s + k, s[k]) == s + k;
      } while (!fresh);
    }
    const Eigen::Vector3f* q[4] = {&pts[s[0]], &pts[s[1]], &pts[s[2]], &pts[s[3]]};
    Model m;
    if (!sphereThrough(q, m) || !plausible(m, p, meanZ)) continue;
    const int count = countInliers(soa, m, t);
    if (count > bestCount) bestCount = count, best = m;
  }
  if (bestCount < 0) return out;
  if (p.refine) {
    const Model refined = refineGeometric(pts, best, t);
    if (refined.c.allFinite() && std::isfinite(refined.r) && plausible(refined, p, meanZ)) best = refined;
  }
  out.centre = best.c;
  out.radius = best.r;
  out.inliers = countInliers(soa, best, t);
  out.valid = true;
  return out;
}

std::vector<Sphere> fitSpheres(const PointCloud& cloud, const std::vector<AppleCluster>& clusters,
                               const SphereFitParams& p, const CancelToken& cancel) {
  std::vector<Sphere> out;
  out.reserve(clusters.size());
  for (std::size_t c = 0; c < clusters.size(); ++c) {
    cancel.check();
    Rng rng = Rng::stream(p.seed, c);
    out.push_back(fitSphereRansac(cloud, clusters[c].indices, p, rng));
  }
  return out;
}

std::vector<Apple> mergeApples(const PointCloud& cloud, const std::vector<AppleCluster>& clusters,
                               const std::vector<Sphere>& spheres, const MergeParams& mp,
                               const SphereFitParams& fit, const CameraIntrinsics* k, const CancelToken& cancel) {
  const std::size_t n = std::min(clusters.size(), spheres.size());
  std::vector<std::size_t> group(n);
  std::iota(group.begin(), group.end(), 0);
  auto find = [&](std::size_t x) {
    while (group[x] != x) x = group[x] = group[group[x]];
    return x;
  };
  // Pairs that overlap, most overlapping first; a union that would put two
  // pieces of one split cluster into one apple is refused, so that a third
  // cluster overlapping both cannot undo the split through the transitive closure.
  struct Pair {
    double overlap;
    std::size_t i, j;
  };
  std::vector<Pair> pairs;
  for (std::size_t i = 0; i < n; ++i) {
    if (!spheres[i].valid) continue;
    for (std::size_t j = i + 1; j < n; ++j) {
      if (!spheres[j].valid) continue;
      const double overlap = spheres[i].radius + spheres[j].radius - (spheres[i].centre - spheres[j].centre).norm();
      if (overlap > mp.margin) pairs.push_back({overlap, i, j});
    }
  }
  std::sort(pairs.begin(), pairs.end(), [](const Pair& a, const Pair& b) {
    return a.overlap != b.overlap ? a.overlap > b.overlap : std::tie(a.i, a.j) < std::tie(b.i, b.j);
  });
  std::vector<std::vector<std::size_t>> membersOf(n);
  for (std::size_t i = 0; i < n; ++i) membersOf[i] = {i};
  auto siblings = [&](std::size_t a, std::size_t b) {
    return clusters[a].parent == clusters[b].parent && clusters[a].circle >= 0 && clusters[b].circle >= 0;
  };
  for (const Pair& pr : pairs) {
    const std::size_t a = find(pr.i), b = find(pr.j);
    if (a == b) continue;
    bool conflict = false;
    if (!mp.mergeSplitPieces)
      for (std::size_t x : membersOf[a])
        for (std::size_t y : membersOf[b]) conflict |= siblings(x, y);
    if (conflict) continue;
    const std::size_t root = std::min(a, b), other = std::max(a, b);
    group[other] = root;
    membersOf[root].insert(membersOf[root].end(), membersOf[other].begin(), membersOf[other].end());
    membersOf[other].clear();
  }
  std::vector<Apple> apples;
  std::vector<int> appleOfRoot(n, -1);
  for (std::size_t i = 0; i < n; ++i) {
    if (!spheres[i].valid) continue;
    const std::size_t r = find(i);
    if (appleOfRoot[r] < 0) {
      appleOfRoot[r] = static_cast<int>(apples.size());
      apples.emplace_back();
    }
    Apple& a = apples[static_cast<std::size_t>(appleOfRoot[r])];
    a.members.push_back(static_cast<int>(i));
    a.indices.insert(a.indices.end(), clusters[i].indices.begin(), clusters[i].indices.end());
  }
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (Apple& a : apples) {
    cancel.check();
    Sphere s = spheres[static_cast<std::size_t>(a.members.front())];
    if (a.members.size() > 1) {
      std::sort(a.indices.begin(), a.indices.end());
      Rng rng = Rng::stream(fit.seed, 1000003 + static_cast<std::uint64_t>(a.members.front()));
      const Sphere merged = fitSphereRansac(cloud, a.indices, fit, rng);
      if (merged.valid) {
        s = merged;
      } else {  // keep the best-supported member's sphere
        for (int m : a.members)
          if (spheres[static_cast<std::size_t>(m)].inliers > s.inliers) s = spheres[static_cast<std::size_t>(m)];
      }
    }
    a.centre = s.centre;
    a.diameter = a.sphereDiameter = 2 * s.radius;
    a.inliers = s.inliers;
    a.u = a.v = nan;
    if (k && a.centre.z() > 0) {
      const Eigen::Vector2d uv = k->project(a.centre);
      a.u = uv.x();
      a.v = uv.y();
    } else if (cloud.isOrganized() && !a.indices.empty()) {
      double su = 0, sv = 0;
      for (std::uint32_t i : a.indices) su += i % cloud.width, sv += i / cloud.width;
      a.u = su / static_cast<double>(a.indices.size());
      a.v = sv / static_cast<double>(a.indices.size());
    }
  }
  return apples;
}

}  // namespace orchard::apples
