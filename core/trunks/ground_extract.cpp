#include "trunks/ground_extract.h"

#include <algorithm>
#include <cmath>
#include <memory>
#include <type_traits>

#include "framework/simd_clones.h"
#include "framework/worker_threads.h"
#include "trunks/fast_math.h"

namespace orchard::trunks {

const ParamBindings<GroundExtractParams>& GroundExtractParams::bindings() {
  static const auto bindings = ParamBindings<GroundExtractParams>()
      .add(&GroundExtractParams::tP, ParamSpec::real("t_p", "T_p - plane distance", 0.25, 0.01, 2, 0.01, "m",
                          "Points of the full cloud closer than this to the ground plane form XYZ_P, "
                          "the ground seen by the polar images (paper: 0.25 m)."))
      .add(&GroundExtractParams::followTerrain,
           ParamSpec::boolean("terrain", "Follow the terrain", true,
                              "Keep the points within T_p of a smooth surface fitted to the ground (a quadratic "
                              "in x, y from the plane's points within T_p), not only of the plane: a slope or a "
                              "hill still has its shadows. Heights above ground stay measured from the plane. "
                              "Off: the paper (the ground is the plane)."))
      .use(&GroundExtractParams::frame, GroundPlaneParams::bindings(), &GroundPlaneParams::frame)
      .add(&GroundExtractParams::measureSampling,
           ParamSpec::boolean("sampling_model", "Adapt to the cloud's sampling", true,
                              "Measure how finely the cloud samples the scene (angular spacing of its points by "
                              "range) and scale the hole tolerances and the point counts of stage 6 by it, so that "
                              "a voxel-downsampled, unorganized or other sensor's cloud gives the trunks its camera "
                              "image would. Off: the paper (counts are raw counts)."));
  return bindings;
}

// Compiled for AVX2 and for baseline x86-64; the loader picks what the CPU has.
ORCHARD_AVX2_CLONES
void toPolar(const float* x, const float* y, std::size_t n, float* range, float* bearing) {
  constexpr float kRadToDeg = 57.2957795f;
#pragma omp simd
  for (std::size_t i = 0; i < n; ++i) {
    range[i] = std::sqrt(x[i] * x[i] + y[i] * y[i]);
    bearing[i] = fastAtan2(y[i], x[i]) * kRadToDeg;
  }
}

namespace {

// A thread's handoff is worth it from about this many points a part.
constexpr std::size_t kPointsPerPart = 100000;

float interpolate(const std::vector<std::pair<float, float>>& curve, float range) {
  auto it = std::lower_bound(curve.begin(), curve.end(), std::make_pair(range, -1e9f));
  if (it == curve.begin()) return curve.front().second;
  if (it == curve.end()) return curve.back().second;
  const auto& [r1, b1] = *it;
  const auto& [r0, b0] = *(it - 1);
  return r1 > r0 ? b0 + (b1 - b0) * (range - r0) / (r1 - r0) : b1;
}

// Where the rays of one image column meet the ground (a ray's direction is
// known from any point it measured, whatever surface that was).
std::vector<std::pair<float, float>> columnOnGround(const PointCloud& cloud, std::uint32_t u, const Eigen::Matrix3f& R,
                                                    float sensorHeight) {
  std::vector<std::pair<float, float>> curve;
  for (std::uint32_t v = 0; v < cloud.height; ++v) {
    const Eigen::Vector3f& q = cloud.points[static_cast<std::size_t>(v) * cloud.width + u];
    if (!q.allFinite()) continue;
    const Eigen::Vector3f d = R * q;
    if (d.z() > -1e-4f * d.norm()) continue;  // at or above the horizon
    const float s = sensorHeight / -d.z();
    const float x = s * d.x(), y = s * d.y();
    curve.emplace_back(std::sqrt(x * x + y * y), fastAtan2(y, x) * 57.2957795f);
  }
  std::sort(curve.begin(), curve.end());
  return curve;
}

// Where the rays f + t l + s u (t fixed: one side plane; s over the view's
// vertical slopes) meet the ground, as columnOnGround gives them.
std::vector<std::pair<float, float>> sidePlaneOnGround(const Eigen::Vector3f& f, const Eigen::Vector3f& l,
                                                       const Eigen::Vector3f& u, float t, float sLow, float sHigh,
                                                       const Eigen::Matrix3f& R, float sensorHeight) {
  constexpr int kRays = 256;
  std::vector<std::pair<float, float>> curve;
  for (int k = 0; k < kRays; ++k) {
    const float s = sLow + (sHigh - sLow) * static_cast<float>(k) / (kRays - 1);
    const Eigen::Vector3f d = R * (f + t * l + s * u);
    if (d.z() > -1e-4f * d.norm()) continue;
    const float scale = sensorHeight / -d.z();
    const float x = scale * d.x(), y = scale * d.y();
    curve.emplace_back(std::sqrt(x * x + y * y), fastAtan2(y, x) * 57.2957795f);
  }
  std::sort(curve.begin(), curve.end());
  return curve;
}

// The extremes of the horizontal (left / forward) and vertical (up /
// forward) slopes of the points ahead of the sensor, and how many are ahead
// and finite. Branch-free and cloned for AVX2, so that it vectorises: a NaN
// point fails every comparison.
struct SlopeExtremes {
  float tLow = INFINITY, tHigh = -INFINITY, sLow = INFINITY, sHigh = -INFINITY;
  std::size_t ahead = 0, finite = 0;
};

ORCHARD_AVX2_CLONES
SlopeExtremes slopeExtremes(const float* xyz, std::size_t n, const Eigen::Vector3f& f, const Eigen::Vector3f& l,
                            const Eigen::Vector3f& u) {
  const float fx = f.x(), fy = f.y(), fz = f.z(), lx = l.x(), ly = l.y(), lz = l.z(), ux = u.x(), uy = u.y(),
              uz = u.z();
  SlopeExtremes e;
  for (std::size_t b = 0; b < n; b += 65536) {  // int counters per block, flushed
    const std::size_t end = std::min(n, b + 65536);
    float tLow = INFINITY, tHigh = -INFINITY, sLow = INFINITY, sHigh = -INFINITY;
    int ahead = 0, finite = 0;
#pragma omp simd reduction(min : tLow, sLow) reduction(max : tHigh, sHigh) reduction(+ : ahead, finite)
    for (std::size_t i = b; i < end; ++i) {
      const float x = xyz[3 * i], y = xyz[3 * i + 1], z = xyz[3 * i + 2];
      const float sum = x + y + z;
      finite += sum - sum == 0.0f ? 1 : 0;
      const float forward = fx * x + fy * y + fz * z;
      const bool valid = forward > 1e-3f;
      ahead += valid ? 1 : 0;
      const float inv = 1.0f / (valid ? forward : 1.0f);
      const float t = (lx * x + ly * y + lz * z) * inv, s = (ux * x + uy * y + uz * z) * inv;
      tLow = std::min(tLow, valid ? t : INFINITY);
      tHigh = std::max(tHigh, valid ? t : -INFINITY);
      sLow = std::min(sLow, valid ? s : INFINITY);
      sHigh = std::max(sHigh, valid ? s : -INFINITY);
    }
    e.tLow = std::min(e.tLow, tLow), e.tHigh = std::max(e.tHigh, tHigh);
    e.sLow = std::min(e.sLow, sLow), e.sHigh = std::max(e.sHigh, sHigh);
    e.ahead += static_cast<std::size_t>(ahead);
    e.finite += static_cast<std::size_t>(finite);
  }
  return e;
}

// From XYZ_S, not the whole cloud: half the points, and a set that does not
// depend on the cloud's order; the view's outermost columns hold hundreds of
// points each, so the sample's extremes are the cloud's to a fraction of a
// pixel.
FieldOfView viewFromPoints(const std::vector<Eigen::Vector3f>& points, InputFrame frame, const Eigen::Matrix3f& R,
                           float sensorHeight) {
  const Eigen::Vector3f f = headingAxis(frame), u = upAxis(frame), l = u.cross(f);
  const SlopeExtremes e = slopeExtremes(points.empty() ? nullptr : points[0].data(), points.size(), f, l, u);
  const float tLow = e.tLow, tHigh = e.tHigh, sLow = e.sLow, sHigh = e.sHigh;
  const std::size_t ahead = e.ahead, finite = e.finite;
  FieldOfView view;
  // Points behind (beyond a stray 0.5 %): no single forward view.
  if (finite == 0 || static_cast<double>(ahead) < 0.995 * static_cast<double>(finite)) return view;
  view.left = sidePlaneOnGround(f, l, u, tHigh, sLow, sHigh, R, sensorHeight);
  view.right = sidePlaneOnGround(f, l, u, tLow, sLow, sHigh, R, sensorHeight);
  return view;
}

}  // namespace

void FieldOfView::limitsAt(float range, float& bearingLeft, float& bearingRight) const {
  bearingLeft = interpolate(left, range);
  bearingRight = interpolate(right, range);
}

ExtractedGround extractGround(const PointCloud& cloud, const std::vector<Eigen::Vector3f>& sample,
                              const Eigen::Isometry3f& T, const GroundExtractParams& p,
                              const CancelToken& cancel, const std::vector<std::uint32_t>* draws) {
  ExtractedGround out;
  out.sensorHeight = T.translation().z();
  if (p.followTerrain) out.terrain = fitTerrain(sample, draws, T, static_cast<float>(p.tP));
  cancel.check();
  const Eigen::Matrix3f R = T.linear();
  const Eigen::Vector3f t = T.translation();
  const float tp = static_cast<float>(p.tP);
  const auto& pts = cloud.points;
  const std::size_t n = pts.size();

  // One pass: the height decides, and the ground-frame x, y of every point
  // are written beside its index; all three are compacted without a branch
  // (about half the points are ground, so a branch would mispredict often).
  // A second pass gathering x, y for the kept indices read the cloud twice.
  // The buffers are written before they are read: not zero-filled.
  // Over several worker threads, each part compacts into its own stretch of
  // the buffers (it keeps at most its own points), and its polar
  // coordinates and indices are then written at its offset: the parts'
  // outputs concatenated in cloud order, as one pass makes them.
  const int parts = partsFor(n, kPointsPerPart);
  out.indices.resize(n);
  // One part compacts straight into the output's indices.
  std::unique_ptr<std::uint32_t[]> partIdx(parts > 1 ? new std::uint32_t[n] : nullptr);
  std::uint32_t* const idxOut = parts > 1 ? partIdx.get() : out.indices.data();
  const std::unique_ptr<float[]> xs(new float[std::max<std::size_t>(n, sample.size())]);
  const std::unique_ptr<float[]> ys(new float[std::max<std::size_t>(n, sample.size())]);
  float* const xo = xs.get();
  float* const yo = ys.get();
  std::vector<std::size_t> keptIn(static_cast<std::size_t>(parts));
  forEachPart(parts, [&](int part) {
    const PartRange r = partRange(n, part, parts);
    // Local copies: what the lambda captures by reference has escaped, and
    // would be reloaded after every store.
    std::uint32_t* const idx = idxOut;
    float* const xo = xs.get();
    float* const yo = ys.get();
    const float* const xyz = n ? pts[0].data() : nullptr;
    const float r20 = R(2, 0), r21 = R(2, 1), r22 = R(2, 2), tz = t.z();
    const float r00 = R(0, 0), r01 = R(0, 1), r02 = R(0, 2), r10 = R(1, 0), r11 = R(1, 1), r12 = R(1, 2);
    const float tx = t.x(), ty = t.y();
    const Terrain terrain = out.terrain;
    // The plane's loop has no surface to evaluate (the terrain is flat on
    // most clouds: terrain.h's gate).
    const auto pass = [&](auto followsTerrain) {
      std::size_t k = r.begin;
      for (std::size_t i = r.begin; i < r.end; ++i) {
        if ((i & 0x3FFFF) == 0) cancel.check();
        const float* q = xyz + 3 * i;
        const float x = r00 * q[0] + r01 * q[1] + r02 * q[2] + tx;
        const float y = r10 * q[0] + r11 * q[1] + r12 * q[2] + ty;
        float z = r20 * q[0] + r21 * q[1] + r22 * q[2] + tz;
        if constexpr (decltype(followsTerrain)::value) z -= terrain.at(x, y);
        idx[k] = static_cast<std::uint32_t>(i);
        xo[k] = x;
        yo[k] = y;
        k += std::fabs(z) <= tp;  // false for NaN
      }
      return k;
    };
    const std::size_t k = terrain.fitPoints > 0 ? pass(std::true_type{}) : pass(std::false_type{});
    keptIn[static_cast<std::size_t>(part)] = k - r.begin;
  });
  std::size_t k = 0;
  for (std::size_t kept : keptIn) k += kept;
  out.indices.resize(k);
  cancel.check();

  // Polar coordinates of XYZ_P.
  out.polar.resize(k);
  forEachPart(parts, [&](int part) {
    const std::size_t from = partRange(n, part, parts).begin, count = keptIn[static_cast<std::size_t>(part)];
    std::size_t to = 0;
    for (int q = 0; q < part; ++q) to += keptIn[static_cast<std::size_t>(q)];
    if (parts > 1) std::copy(idxOut + from, idxOut + from + count, out.indices.data() + to);
    toPolar(xo + from, yo + from, count, out.polar.range.data() + to, out.polar.bearing.data() + to);
  });
  cancel.check();

  const std::size_t m = sample.size();
  out.sampleHeight.resize(m);
  out.samplePolar.resize(m);
  const int sampleParts = partsFor(m, kPointsPerPart);
  forEachPart(sampleParts, [&](int part) {
    const PartRange r = partRange(m, part, sampleParts);
    // Local copies (a float store could otherwise alias the captured R, t).
    const Eigen::Matrix3f Rl = R;
    const Eigen::Vector3f tl = t;
    const Eigen::Vector3f* const in = sample.data();
    float* const height = out.sampleHeight.data();
    for (std::size_t j = r.begin; j < r.end; ++j) {
      const Eigen::Vector3f g = Rl * in[j] + tl;
      xo[j] = g.x();
      yo[j] = g.y();
      height[j] = g.z();
    }
    toPolar(xo + r.begin, yo + r.begin, r.end - r.begin, out.samplePolar.range.data() + r.begin,
            out.samplePolar.bearing.data() + r.begin);
  });

  if (cloud.isOrganized() && cloud.width >= 2 && static_cast<std::size_t>(cloud.width) * cloud.height == n) {
    auto a = columnOnGround(cloud, 0, R, t.z());
    auto b = columnOnGround(cloud, cloud.width - 1, R, t.z());
    const auto meanBearing = [](const std::vector<std::pair<float, float>>& c) {
      double s = 0;
      for (const auto& e : c) s += e.second;
      return c.empty() ? 0.0 : s / c.size();
    };
    if (meanBearing(a) < meanBearing(b)) std::swap(a, b);
    out.fov.left = std::move(a);
    out.fov.right = std::move(b);
  } else {
    out.fov = viewFromPoints(sample, p.frame, R, t.z());
  }
  return out;
}

}  // namespace orchard::trunks
