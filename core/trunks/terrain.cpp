#include "trunks/terrain.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Cholesky>

#include "framework/simd_clones.h"
#include "trunks/point_draw.h"

namespace orchard::trunks {
namespace {

constexpr int kRounds = 4;
// The band narrows: T_p twice to follow the ground's shape, then a half and
// a quarter of it, where grass, crates and trunk feet in the wide band no
// longer lift the surface (it converges on the densest layer, the ground).
constexpr float kBandShare[kRounds + 1] = {1.f, 1.f, 0.5f, 0.25f, 0.25f};
constexpr std::size_t kMinPoints = 200;
// The surface only where it explains the ground better than the plane: more
// points within the narrow band. A flat ground, the plane a good fit of it,
// leaves the two within a percent; a slope or a hill puts a tenth or more of
// them in the surface's band only.
constexpr double kMinGain = 1.05;
// Coordinates are divided by this in the sums, so that the fourth powers of
// a 20 m view stay near 1 (float sums, well-conditioned equations).
constexpr float kScale = 10.f;

// The fit's points in the ground frame, x and y scaled: the smallest draws,
// or a stride.
struct FitPoints {
  std::vector<float> u, v, z;
};
FitPoints fitPoints(const std::vector<Eigen::Vector3f>& sample, const std::vector<std::uint32_t>* draws,
                    const Eigen::Isometry3f& T) {
  const std::size_t n = sample.size();
  FitPoints out;
  const std::size_t expect = std::min(n, kTerrainFitPoints + kTerrainFitPoints / 4);
  out.u.reserve(expect), out.v.reserve(expect), out.z.reserve(expect);
  const auto add = [&](const Eigen::Vector3f& p) {
    const Eigen::Vector3f g = T * p;
    if (!g.allFinite()) return;
    out.u.push_back(g.x() / kScale);
    out.v.push_back(g.y() / kScale);
    out.z.push_back(g.z());
  };
  if (draws && draws->size() == n && n > kTerrainFitPoints) {
    // The draws are spread evenly below their largest: a threshold takes a
    // known fraction (about kTerrainFitPoints, to its square root).
    const double span = double(largestDraw(draws->data(), n)) + 1;
    const auto below = static_cast<std::uint64_t>(span * static_cast<double>(kTerrainFitPoints) / n);
    const std::uint32_t* const d = draws->data();
    for (std::size_t i = 0; i < n; ++i)
      if (d[i] < below) add(sample[i]);
  } else {
    const std::size_t stride = std::max<std::size_t>(1, n / kTerrainFitPoints);
    for (std::size_t i = 0; i < n; i += stride) add(sample[i]);
  }
  return out;
}

// Sums over the points within `within` of the surface c (scaled
// coordinates): the 15 monomials u^a v^b (a + b <= 4) and z times the six
// of degree <= 2, in float over blocks, flushed to double; the band's count
// and (extremes) the surface's range over it.
struct Moments {
  double m[15] = {}, zf[6] = {};
  std::size_t count = 0;
  float lo = INFINITY, hi = -INFINITY;
};
// Monomial index of u^a v^b in m[].
constexpr int kMono[5][5] = {{0, 2, 5, 9, 14}, {1, 4, 8, 13, -1}, {3, 7, 12, -1, -1}, {6, 11, -1, -1, -1}, {10, -1, -1, -1, -1}};

ORCHARD_AVX2_CLONES
Moments momentsWithin(const float* u, const float* v, const float* z, std::size_t n, const float* c,
                      float within, bool extremes) {
  Moments out;
  const float c0 = c[0], c1 = c[1], c2 = c[2], c3 = c[3], c4 = c[4], c5 = c[5];
  constexpr std::size_t kBlock = 1024;
  float w[kBlock], h[kBlock];
  for (std::size_t b = 0; b < n; b += kBlock) {
    const std::size_t e = std::min(n, b + kBlock), len = e - b;
    const float *ub = u + b, *vb = v + b, *zb = z + b;
    // In two loops of at most a dozen sums each: one loop of all 21 would
    // spill the vector registers.
    float s1 = 0, su = 0, sv = 0, suu = 0, suv = 0, svv = 0, z1 = 0, zu = 0, zv = 0, zuu = 0, zuv = 0, zvv = 0;
#pragma omp simd reduction(+ : s1, su, sv, suu, suv, svv, z1, zu, zv, zuu, zuv, zvv)
    for (std::size_t i = 0; i < len; ++i) {
      const float x = ub[i], y = vb[i], uu = x * x, uv = x * y, vv = y * y;
      h[i] = c0 + c1 * x + c2 * y + c3 * uu + c4 * uv + c5 * vv;
      const float wi = std::fabs(zb[i] - h[i]) < within ? 1.f : 0.f;
      w[i] = wi;
      const float wz = wi * zb[i];
      s1 += wi, su += wi * x, sv += wi * y, suu += wi * uu, suv += wi * uv, svv += wi * vv;
      z1 += wz, zu += wz * x, zv += wz * y, zuu += wz * uu, zuv += wz * uv, zvv += wz * vv;
    }
    float suuu = 0, suuv = 0, suvv = 0, svvv = 0, s4u = 0, s3u1v = 0, s2u2v = 0, s1u3v = 0, s4v = 0;
#pragma omp simd reduction(+ : suuu, suuv, suvv, svvv, s4u, s3u1v, s2u2v, s1u3v, s4v)
    for (std::size_t i = 0; i < len; ++i) {
      const float x = ub[i], y = vb[i], uu = w[i] * x * x, vv = w[i] * y * y;
      suuu += uu * x, suuv += uu * y, suvv += vv * x, svvv += vv * y;
      s4u += uu * x * x, s3u1v += uu * x * y, s2u2v += uu * y * y, s1u3v += vv * x * y, s4v += vv * y * y;
    }
    // m[] in kMono's order: 1, u, v, uu, uv, vv, uuu, uuv, uvv, vvv, u4, u3v, u2v2, uv3, v4.
    const float mono[15] = {s1, su, sv, suu, suv, svv, suuu, suuv, suvv, svvv, s4u, s3u1v, s2u2v, s1u3v, s4v};
    for (int k = 0; k < 15; ++k) out.m[k] += mono[k];
    const float zs[6] = {z1, zu, zv, zuu, zuv, zvv};
    for (int k = 0; k < 6; ++k) out.zf[k] += zs[k];
    if (extremes)
      for (std::size_t i = 0; i < len; ++i)
        if (w[i] > 0) out.lo = std::min(out.lo, h[i]), out.hi = std::max(out.hi, h[i]);
  }
  out.count = static_cast<std::size_t>(out.m[0] + 0.5);
  return out;
}

// The features' exponents (a, b) of u^a v^b: 1, u, v, u^2, uv, v^2.
constexpr int kExp[6][2] = {{0, 0}, {1, 0}, {0, 1}, {2, 0}, {1, 1}, {0, 2}};

}  // namespace

Terrain fitTerrain(const std::vector<Eigen::Vector3f>& sample, const std::vector<std::uint32_t>* draws,
                   const Eigen::Isometry3f& T, float band) {
  const FitPoints pts = fitPoints(sample, draws, T);
  const std::size_t n = pts.z.size();
  float c[6] = {0, 0, 0, 0, 0, 0};  // scaled coordinates; the plane to start
  for (int round = 0;; ++round) {
    const float within = band * kBandShare[round];
    const Moments m = momentsWithin(pts.u.data(), pts.v.data(), pts.z.data(), n, c, within, round == kRounds);
    // Too few points in band: the plane (a surface that ran off, too).
    if (m.count < kMinPoints) return Terrain{};
    if (round == kRounds) {
      const float zero[6] = {0, 0, 0, 0, 0, 0};
      const Moments flat = momentsWithin(pts.u.data(), pts.v.data(), pts.z.data(), n, zero, within, false);
      if (static_cast<double>(m.count) < kMinGain * static_cast<double>(flat.count)) return Terrain{};
      Terrain t;
      const float s2 = kScale * kScale;
      const float unscale[6] = {1, kScale, kScale, s2, s2, s2};
      for (int k = 0; k < 6; ++k) t.c[static_cast<std::size_t>(k)] = c[k] / unscale[k];
      t.lo = m.lo, t.hi = m.hi;
      t.fitPoints = static_cast<int>(m.count);
      return t;
    }
    Eigen::Matrix<double, 6, 6> A;
    Eigen::Matrix<double, 6, 1> b;
    for (int i = 0; i < 6; ++i) {
      for (int j = 0; j < 6; ++j) A(i, j) = m.m[kMono[kExp[i][0] + kExp[j][0]][kExp[i][1] + kExp[j][1]]];
      b(i) = m.zf[i];
    }
    // A little ridge: a view whose ground spans one direction only (a narrow
    // camera's) leaves some terms weakly constrained; they stay near 0.
    A.diagonal() += 1e-6 * A.diagonal() + Eigen::Matrix<double, 6, 1>::Constant(1e-9 * static_cast<double>(m.count));
    const Eigen::Matrix<double, 6, 1> s = A.ldlt().solve(b);
    if (!s.allFinite()) return Terrain{};
    for (int k = 0; k < 6; ++k) c[k] = static_cast<float>(s[k]);
  }
}

}  // namespace orchard::trunks
