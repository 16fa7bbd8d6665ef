#include "trunks/ground_plane.h"

#include "trunks/sampling.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>

#include "framework/errors.h"
#include "framework/simd_clones.h"
#include "framework/rng.h"
#include "framework/worker_threads.h"
#include "trunks/point_draw.h"

namespace orchard::trunks {

const ParamBindings<GroundPlaneParams>& GroundPlaneParams::bindings() {
  static const auto bindings = ParamBindings<GroundPlaneParams>()
      .add(&GroundPlaneParams::frame, ParamSpec::choice("input_frame", "Input axes", {"body", "optical"}, 0,
                        "Axes of the input cloud: body (REP-103: x forward, y left, z up) or "
                        "optical (x right, y down, z forward, as many stereo SDKs write)."))
      .add(&GroundPlaneParams::iterations, ParamSpec::integer("ransac_iterations", "RANSAC iterations", 200, 1, 100000, "",
                         "Plane hypotheses drawn from XYZ_S."))
      .add(&GroundPlaneParams::threshold, ParamSpec::real("ransac_threshold", "RANSAC inlier distance", 0.08, 0.005, 2, 0.005, "m",
                      "A sample point closer than this to a hypothesis supports it; the refit "
                      "uses the same distance."))
      .add(&GroundPlaneParams::scorePoints, ParamSpec::integer("ransac_score_points", "RANSAC scoring points", 4000, 100, 10000000, "points",
                         "Hypotheses are scored on this random subset of XYZ_S (the support of a "
                         "plane is estimated to about 1 %, which is enough to rank them); the "
                         "winner is refitted on all of XYZ_S."))
      .add(&GroundPlaneParams::maxTiltDeg, ParamSpec::real("max_tilt", "Max ground tilt", 40, 0, 90, 1, "deg",
                      "Hypotheses whose normal is further than this from the sensor's up axis "
                      "are not ground (walls of canopy, trunks)."))
      .add(&GroundPlaneParams::refit, ParamSpec::boolean("ransac_refit", "Least-squares refit", true,
                         "Refit the RANSAC plane by least squares on its inliers (the paper's "
                         "'least square regression using a RANSAC algorithm')."))
      .add(&GroundPlaneParams::lowest, ParamSpec::boolean("ground_lowest", "Ground is the lowest surface", true,
                         "A hypothesis loses a point of support for each point more than twice the inlier "
                         "distance below it: nothing stands under the ground. Against planes through near "
                         "ground and the tops of grass or low crowns beyond it, which tilted the ground by "
                         "4-5 degrees. Off: the paper (support alone)."))
      .use(&GroundPlaneParams::seed, SamplingParams::bindings(), &SamplingParams::seed);
  return bindings;
}

Eigen::Vector3f upAxis(InputFrame f) {
  return f == InputFrame::Body ? Eigen::Vector3f(0, 0, 1) : Eigen::Vector3f(0, -1, 0);
}
Eigen::Vector3f headingAxis(InputFrame f) {
  return f == InputFrame::Body ? Eigen::Vector3f(1, 0, 0) : Eigen::Vector3f(0, 0, 1);
}

bool fitPlaneLeastSquares(const std::vector<Eigen::Vector3f>& pts, Eigen::Vector3f& normal, float& d) {
  if (pts.size() < 3) return false;
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& p : pts) mean += p.cast<double>();
  mean /= static_cast<double>(pts.size());
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (const auto& p : pts) {
    const Eigen::Vector3d q = p.cast<double>() - mean;
    cov.noalias() += q * q.transpose();
  }
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(cov);
  if (es.info() != Eigen::Success) return false;
  if (es.eigenvalues()(1) <= 1e-12 * std::max(1.0, es.eigenvalues()(2))) return false;  // collinear
  const Eigen::Vector3d n = es.eigenvectors().col(0);
  normal = n.cast<float>();
  d = static_cast<float>(-n.dot(mean));
  return true;
}

namespace {

// Orients (n, d) so n points to the sensor's side of the plane (d > 0 when the
// sensor origin is above it) and roughly along the up axis.
void orient(Eigen::Vector3f& n, float& d, const Eigen::Vector3f& up) {
  if (n.dot(up) < 0) {
    n = -n;
    d = -d;
  }
}

// First and second moments of the points within thr of a plane, accumulated
// without building an inlier list (one streaming pass; the mask is a multiply,
// not a branch). Coordinates are taken relative to the plane's foot point so
// the float products stay small before they reach the double sums.
struct PlaneMoments {
  double count = 0, sumSquaredResidual = 0;
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();
  Eigen::Vector3d s = Eigen::Vector3d::Zero();
  Eigen::Matrix3d ss = Eigen::Matrix3d::Zero();

  bool fit(Eigen::Vector3f& normal, float& d) const {
    if (count < 3) return false;
    const Eigen::Vector3d mean = s / count;
    const Eigen::Matrix3d cov = ss / count - mean * mean.transpose();
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(cov);
    if (es.info() != Eigen::Success || es.eigenvalues()(1) <= 1e-12 * std::max(1.0, es.eigenvalues()(2))) return false;
    const Eigen::Vector3d n = es.eigenvectors().col(0);
    normal = n.cast<float>();
    d = static_cast<float>(-n.dot(mean + origin));
    return true;
  }
};

// Every stride-th point only: the refit of a plane needs tens of thousands of
// points, not all of XYZ_S (the sample is already uniformly random).
ORCHARD_AVX2_CLONES
PlaneMoments inlierMoments(const std::vector<Eigen::Vector3f>& pts, const Eigen::Vector3f& n, float d, float thr,
                           std::size_t stride) {
  PlaneMoments m;
  const Eigen::Vector3f o = -d * n;
  m.origin = o.cast<double>();
  // Float partial sums over blocks of 4096 points, flushed to double.
  double c = 0, r2 = 0, sx = 0, sy = 0, sz = 0, xx = 0, xy = 0, xz = 0, yy = 0, yz = 0, zz = 0;
  const float ox = o.x(), oy = o.y(), oz = o.z(), nx = n.x(), ny = n.y(), nz = n.z();
  const float* base = pts.empty() ? nullptr : pts[0].data();
  const std::size_t count = (pts.size() + stride - 1) / stride;
  for (std::size_t b = 0; b < count; b += 4096) {
    float fc = 0, fr2 = 0, fx = 0, fy = 0, fz = 0, fxx = 0, fxy = 0, fxz = 0, fyy = 0, fyz = 0, fzz = 0;
    const std::size_t e = std::min(count, b + 4096);
#pragma omp simd reduction(+ : fc, fr2, fx, fy, fz, fxx, fxy, fxz, fyy, fyz, fzz)
    for (std::size_t i = b; i < e; ++i) {
      const float* q = base + 3 * i * stride;
      const float x = q[0] - ox, y = q[1] - oy, z = q[2] - oz;
      const float r = nx * x + ny * y + nz * z;
      const float w = std::fabs(r) < thr ? 1.f : 0.f;
      fc += w;
      fr2 += w * r * r;
      fx += w * x, fy += w * y, fz += w * z;
      fxx += w * x * x, fxy += w * x * y, fxz += w * x * z;
      fyy += w * y * y, fyz += w * y * z, fzz += w * z * z;
    }
    c += fc, r2 += fr2, sx += fx, sy += fy, sz += fz;
    xx += fxx, xy += fxy, xz += fxz, yy += fyy, yz += fyz, zz += fzz;
  }
  m.count = c;
  m.sumSquaredResidual = r2;
  m.s = {sx, sy, sz};
  m.ss << xx, xy, xz, xy, yy, yz, xz, yz, zz;
  return m;
}

// The sample's draws (point_draw.h): those of randomSample when given (not
// copied), else computed into `own`.
const std::vector<std::uint32_t>& sampleDraws(const std::vector<Eigen::Vector3f>& sample, std::uint32_t seedMix,
                                              const std::vector<std::uint32_t>* given,
                                              std::vector<std::uint32_t>& own) {
  if (given && given->size() == sample.size()) return *given;
  own.resize(sample.size());
  for (std::size_t i = 0; i < sample.size(); ++i) own[i] = pointDraw(sample[i], seedMix);
  return own;
}

// Two subsets of the sample by draw, in one pass: the hypotheses' pool (about
// poolSize points, sorted by draw: its order is what the random picks index)
// and the refit's (about refitSize, in the sample's order: its sums do not
// depend on order). A sample's draws are spread evenly below the largest of
// them, so a threshold on the draw takes a known fraction; the counts vary by
// their square root, which nothing here needs exact.
void drawSubsets(const std::vector<Eigen::Vector3f>& sample, const std::vector<std::uint32_t>& draw,
                 std::size_t poolSize, std::size_t refitSize, std::vector<Eigen::Vector3f>& pool,
                 std::vector<Eigen::Vector3f>& refit) {
  const std::size_t n = sample.size();
  const double span = double(largestDraw(draw.data(), draw.size())) + 1;
  const auto below = [&](std::size_t count) {
    return static_cast<std::uint64_t>(std::min(1.0, static_cast<double>(count) / n) * span);
  };
  const std::uint64_t poolBelow = below(poolSize), refitBelow = below(refitSize);
  std::vector<std::pair<std::uint32_t, std::uint32_t>> chosen;  // (draw, index)
  chosen.reserve(poolSize + poolSize / 4);
  refit.clear();
  refit.reserve(refitSize + refitSize / 4);
  for (std::size_t i = 0; i < n; ++i) {
    if (draw[i] < refitBelow) refit.push_back(sample[i]);
    if (draw[i] < poolBelow) chosen.emplace_back(draw[i], static_cast<std::uint32_t>(i));
  }
  // Equal draws are the same point (or a 2^-32 coincidence): either order.
  std::sort(chosen.begin(), chosen.end(), [&](const auto& a, const auto& b) { return a.first < b.first; });
  pool.clear();
  for (const auto& c : chosen) pool.push_back(sample[c.second]);
  if (pool.size() < 3) pool = sample;
  if (refit.size() < 3) refit = sample;
}

}  // namespace

GroundPlane fitGroundPlane(const std::vector<Eigen::Vector3f>& sample, const GroundPlaneParams& p,
                           const CancelToken& cancel, const std::vector<std::uint32_t>* draws) {
  const std::size_t n = sample.size();
  if (n < 3) throw Error("ground plane: the cloud has fewer than 3 valid points");
  // Hypotheses and the scoring subset come from a pool: the sample's points
  // with the smallest draws (point_draw.h), in draw order. The pool, and so
  // the plane, is the same whatever order the cloud's points came in.
  const std::size_t m = std::min<std::size_t>(n, static_cast<std::size_t>(p.scorePoints));
  std::vector<std::uint32_t> ownDraws;
  const std::vector<std::uint32_t>& draw = sampleDraws(sample, drawSeed(p.seed, 2), draws, ownDraws);
  std::vector<Eigen::Vector3f> pool, refitSet;
  // The refit needs tens of thousands of points, not all of XYZ_S: about
  // 50,000, chosen by draw (a stride would depend on the cloud's order).
  drawSubsets(sample, draw, std::max<std::size_t>(m, 4096), 50000, pool, refitSet);
  Rng rng = Rng::stream(p.seed, 2);
  const auto pick = [&] { return pool[rng.below(static_cast<std::uint32_t>(pool.size()))]; };
  // Scoring subset: the same points for every hypothesis.
  const std::vector<Eigen::Vector3f>& subset = m == n ? sample : pool;

  const Eigen::Vector3f up = upAxis(p.frame);
  const float cosTilt = static_cast<float>(std::cos(p.maxTiltDeg * M_PI / 180.0));
  const float thr = static_cast<float>(p.threshold);
  // Clearly below a hypothesis (ground_lowest): beyond the noise of its inliers.
  const float under = -2 * thr;
  // The hypotheses first, in the random stream's order (a degenerate or
  // tilted one still uses its three picks), then scored over the worker
  // threads; the first best in hypothesis order wins, as in one loop.
  struct Hypothesis {
    Eigen::Vector3f n;
    float d;
  };
  std::vector<Hypothesis> hypotheses;
  hypotheses.reserve(static_cast<std::size_t>(p.iterations));
  for (int it = 0; it < p.iterations; ++it) {
    const Eigen::Vector3f a = pick(), b = pick(), c = pick();
    Eigen::Vector3f nn = (b - a).cross(c - a);
    const float len = nn.norm();
    if (len < 1e-6f) continue;
    nn /= len;
    if (std::fabs(nn.dot(up)) < cosTilt) continue;
    if (nn.dot(up) < 0) nn = -nn;  // up: what lies below it is told apart
    hypotheses.push_back({nn, -nn.dot(a)});
  }
  struct Best {
    int score = std::numeric_limits<int>::min();  // support, less what is below (ground_lowest)
    int support = -1;                               // inliers
    std::size_t at = 0;
  };
  const int parts = partsFor(hypotheses.size() * subset.size(), 200000);
  std::vector<Best> bestOf(static_cast<std::size_t>(parts));
  forEachPart(parts, [&](int part) {
    const PartRange r = partRange(hypotheses.size(), part, parts);
    Best& best = bestOf[static_cast<std::size_t>(part)];
    for (std::size_t h = r.begin; h < r.end; ++h) {
      if ((h & 31) == 0) cancel.check();
      const Eigen::Vector3f nn = hypotheses[h].n;
      const float dd = hypotheses[h].d;
      int support = 0, below = 0;
      for (const auto& q : subset) {
        const float dist = nn.dot(q) + dd;
        support += std::fabs(dist) < thr;
        below += dist < under;
      }
      const int score = p.lowest ? support - below : support;
      if (score > best.score) best = {score, support, h};
    }
  });
  Best best;
  for (const Best& b : bestOf)
    if (b.score > best.score) best = b;
  const bool found = best.support >= 0;
  Eigen::Vector3f bestN = found ? hypotheses[best.at].n : Eigen::Vector3f(0, 0, 0);
  float bestD = found ? hypotheses[best.at].d : 0.f;
  if (best.support < 3)
    throw Error("ground plane: no plane within " + std::to_string(static_cast<int>(p.maxTiltDeg)) +
                " deg of the sensor's up axis has support; is input_frame right?");

  GroundPlane plane;
  plane.iterations = p.iterations;
  // Two refit rounds: the second uses the inliers of the refitted plane, which
  // removes the bias of the 3-point hypothesis.
  for (int round = 0; round < (p.refit ? 2 : 0); ++round) {
    cancel.check();
    const PlaneMoments m = inlierMoments(refitSet, bestN, bestD, thr, 1);
    Eigen::Vector3f nn;
    float dd;
    if (!m.fit(nn, dd)) break;
    bestN = nn;
    bestD = dd;
  }
  orient(bestN, bestD, up);
  const PlaneMoments support = inlierMoments(refitSet, bestN, bestD, thr, 1);
  plane.normal = bestN;
  plane.d = bestD;
  plane.sampleInliers = static_cast<int>(support.count * static_cast<double>(n) / refitSet.size());  // estimate
  plane.rms = support.count ? static_cast<float>(std::sqrt(support.sumSquaredResidual / support.count)) : 0.f;
  return plane;
}

Eigen::Isometry3f groundFromInput(const GroundPlane& plane, InputFrame frame) {
  const Eigen::Vector3f z = plane.normal.normalized();
  Eigen::Vector3f x = headingAxis(frame) - headingAxis(frame).dot(z) * z;
  if (x.norm() < 1e-4f) x = upAxis(frame).cross(z);  // sensor looking straight down
  x.normalize();
  const Eigen::Vector3f y = z.cross(x);
  Eigen::Matrix3f R;
  R.row(0) = x;
  R.row(1) = y;
  R.row(2) = z;
  const Eigen::Vector3f origin = -plane.d * z;  // foot of the perpendicular from the sensor
  Eigen::Isometry3f T = Eigen::Isometry3f::Identity();
  T.linear() = R;
  T.translation() = -R * origin;
  return T;
}

}  // namespace orchard::trunks
