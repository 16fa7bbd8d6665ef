// renderAppleScene: z-buffered ray casting (each primitive tests only the
// pixels of its projected bounding box, so a 640x480 frame of ~900 leaves takes
// tens of milliseconds), shading, then the sensor: colour blur and noise,
// depth registration shadows, mixed and dropped pixels at depth edges,
// weak-return dropouts and z^2 noise; finally the truth from the labels.
#include "synth/apple_camera.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <opencv2/imgproc.hpp>

#include "framework/rng.h"
#include "synth/smooth_field.h"

namespace orchard {

namespace {

using Eigen::Vector3d;
using Geometry = AppleSceneGeometry;

enum : std::uint64_t { kTextureStream = 21, kColourNoiseStream = 22, kDepthStream = 23, kFieldStream = 24 };
constexpr double kInf = std::numeric_limits<double>::infinity();
// Hit codes in the z-buffer besides primitive indices.
constexpr int kHitNone = -1, kHitGround = -2, kHitBack = -3;

struct Camera {
  CameraIntrinsics K;
  Vector3d ray(double u, double v) const { return Vector3d((u - K.cx) / K.fx, (v - K.cy) / K.fy, 1).normalized(); }
};

// Rays start at the camera centre (the origin), so each test is in closed form.
bool hitSphere(const Vector3d& d, const Vector3d& c, double r, double& t) {
  const double b = d.dot(c), h = b * b - (c.squaredNorm() - r * r);
  if (h < 0) return false;
  t = b - std::sqrt(h);
  return t > 1e-6;
}

// A leaf in its own scaled frame is the unit sphere: o = M (0 - c), M = S^-1 A.
struct LeafFrame {
  Eigen::Matrix3d M;
  Vector3d o;
};
bool hitLeaf(const Vector3d& d, const LeafFrame& f, double& t) {
  const Vector3d dd = f.M * d;
  const double a = dd.squaredNorm(), b = f.o.dot(dd), c = f.o.squaredNorm() - 1, h = b * b - a * c;
  if (h < 0) return false;
  t = (-b - std::sqrt(h)) / a;
  return t > 1e-6;
}

// Capsule: the nearest entry into its cylinder or either end sphere.
bool hitStick(const Vector3d& d, const Geometry::Stick& s, double& t) {
  const Vector3d ba = s.b - s.a, oa = -s.a;
  const double baba = ba.squaredNorm(), bard = ba.dot(d), baoa = ba.dot(oa), r = s.radius;
  double best = kInf, tt;
  const double a = baba - bard * bard;
  if (a > 1e-12 * baba) {
    const double b = baba * d.dot(oa) - baoa * bard, c = baba * oa.squaredNorm() - baoa * baoa - r * r * baba;
    const double h = b * b - a * c;
    if (h >= 0) {
      tt = (-b - std::sqrt(h)) / a;
      const double y = baoa + tt * bard;
      if (tt > 1e-6 && y > 0 && y < baba) best = tt;
    }
  }
  if (hitSphere(d, s.a, r, tt)) best = std::min(best, tt);
  if (hitSphere(d, s.b, r, tt)) best = std::min(best, tt);
  t = best;
  return best < kInf;
}

Vector3d stickNormal(const Vector3d& p, const Geometry::Stick& s) {
  const Vector3d ab = s.b - s.a;
  const double k = std::clamp((p - s.a).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
  return (p - (s.a + k * ab)).normalized();
}

// Pixel rectangle covering the projection of a 3D box in front of the camera
// (the hull of its projected corners); false when nothing of it is in front.
struct PixelRect {
  int u0 = 0, v0 = 0, u1 = -1, v1 = -1;
};
bool projectBox(const CameraIntrinsics& K, const Vector3d& lo, const Vector3d& hi, PixelRect& r) {
  if (hi.z() <= 0.05) return false;
  double umin = kInf, umax = -kInf, vmin = kInf, vmax = -kInf;
  const double zlo = std::max(lo.z(), 0.05);
  for (int k = 0; k < 8; ++k) {
    const Vector3d p((k & 1) ? hi.x() : lo.x(), (k & 2) ? hi.y() : lo.y(), (k & 4) ? hi.z() : zlo);
    const Eigen::Vector2d q = K.project(p);
    umin = std::min(umin, q.x()), umax = std::max(umax, q.x());
    vmin = std::min(vmin, q.y()), vmax = std::max(vmax, q.y());
  }
  r = {static_cast<int>(std::floor(umin)) - 1, static_cast<int>(std::floor(vmin)) - 1,
       static_cast<int>(std::ceil(umax)) + 1, static_cast<int>(std::ceil(vmax)) + 1};
  return true;
}

double smoothstep(double a, double b, double x) {
  const double t = std::clamp((x - a) / (b - a), 0.0, 1.0);
  return t * t * (3 - 2 * t);
}

// Share of blush at a point of the fruit (local unit normal nl): the side
// facing the blush axis, with streaks along the meridians as on real fruit,
// so red and yellow-green alternate pixel by pixel near the border.
double blushWeight(const Geometry::Apple& a, const Vector3d& nl) {
  if (a.blushShare <= 0) return 0;
  const double p1 = (a.pattern & 0xFF) / 40.0, p2 = ((a.pattern >> 8) & 0xFF) / 40.0;
  const double phi = std::atan2(nl.x(), nl.z()), th = nl.y();
  const double streak = 0.6 * std::sin(11 * phi + 2 * th + p1) + 0.4 * std::sin(23 * phi + p2);
  return smoothstep(-0.12, 0.12, nl.dot(a.blushAxis) - (1 - 2 * a.blushShare) + 0.3 * streak);
}

}  // namespace

CameraIntrinsics appleCameraIntrinsics(const AppleCamera& c) {
  CameraIntrinsics K;
  K.width = c.width;
  K.height = c.height;
  K.fx = K.fy = 0.5 * c.width / std::tan(0.5 * c.hfovDeg * M_PI / 180);
  K.cx = 0.5 * (c.width - 1);
  K.cy = 0.5 * (c.height - 1);
  K.depthUnitM = 0.001;
  return K;
}

double appleDepthSigma(const AppleCamera& c, double z) { return c.noise ? c.depthNoiseAt1m * z * z : 0; }

SyntheticAppleFrame renderAppleScene(const AppleScene& scene, const AppleCamera& cam, std::uint64_t seed) {
  const Geometry& geo = scene.geometry;
  const Camera C{appleCameraIntrinsics(cam)};
  const CameraIntrinsics& K = C.K;
  const int W = K.width, H = K.height;
  const std::size_t N = static_cast<std::size_t>(W) * H;
  const int nA = static_cast<int>(geo.apples.size()), nL = static_cast<int>(geo.leaves.size());

  // 1. Z-buffer of exact ray hits.
  std::vector<double> tbuf(N, kInf);
  std::vector<int> hit(N, kHitNone);
  std::vector<int> disc(nA, 0);
  auto raster = [&](const Vector3d& lo, const Vector3d& hi, int code, bool countDisc, auto&& test) {
    PixelRect r;
    if (!projectBox(K, lo, hi, r)) return;
    if (!countDisc) r = {std::max(r.u0, 0), std::max(r.v0, 0), std::min(r.u1, W - 1), std::min(r.v1, H - 1)};
    for (int v = r.v0; v <= r.v1; ++v)
      for (int u = r.u0; u <= r.u1; ++u) {
        double t;
        if (!test(C.ray(u, v), t)) continue;
        if (countDisc) ++disc[code];  // the whole silhouette, also outside the image
        if (u < 0 || v < 0 || u >= W || v >= H) continue;
        const std::size_t i = static_cast<std::size_t>(v) * W + u;
        if (t < tbuf[i]) tbuf[i] = t, hit[i] = code;
      }
  };
  for (int k = 0; k < nA; ++k) {
    const auto& a = geo.apples[k];
    const Vector3d e = Vector3d::Constant(a.radius);
    raster(a.centre - e, a.centre + e, k, true,
           [&](const Vector3d& d, double& t) { return hitSphere(d, a.centre, a.radius, t); });
  }
  for (int k = 0; k < nL; ++k) {
    const auto& l = geo.leaves[k];
    const LeafFrame f{l.semi.cwiseInverse().asDiagonal() * l.axes, -(l.semi.cwiseInverse().asDiagonal() * l.axes * l.centre)};
    // Half-extent of the ellipsoid along each camera axis: norm of A^T S's rows.
    const Vector3d e = (l.axes.transpose() * l.semi.asDiagonal()).rowwise().norm();
    raster(l.centre - e, l.centre + e, nA + k, false, [&](const Vector3d& d, double& t) { return hitLeaf(d, f, t); });
  }
  for (std::size_t k = 0; k < geo.sticks.size(); ++k) {
    const auto& s = geo.sticks[k];
    const Vector3d e = Vector3d::Constant(s.radius);
    raster(s.a.cwiseMin(s.b) - e, s.a.cwiseMax(s.b) + e, nA + nL + static_cast<int>(k), false,
           [&](const Vector3d& d, double& t) { return hitStick(d, s, t); });
  }
  for (int v = 0; v < H; ++v)
    for (int u = 0; u < W; ++u) {
      const std::size_t i = static_cast<std::size_t>(v) * W + u;
      const Vector3d d = C.ray(u, v);
      const double tg = d.y() > 1e-9 ? geo.groundY / d.y() : kInf, tb = geo.backZ / d.z();
      if (std::min(tg, tb) < tbuf[i]) tbuf[i] = std::min(tg, tb), hit[i] = tg < tb ? kHitGround : kHitBack;
    }

  // 2. Shading: diffuse light from above and the aisle side (the paper worked
  // under a shade cloth: no hard shadows), per-object illumination, a smooth
  // light field across the image, vignetting, specular highlights on the waxy
  // fruit, and a little per-pixel texture (lenticels, veins).
  const Vector3d L = Vector3d(0.3, -0.85, -0.45).normalized();
  const SmoothField light(W, H, std::max(8, W / 10), Rng::stream(seed, kFieldStream));
  const std::uint64_t texSeed = Rng::stream(seed, kTextureStream).next();
  cv::Mat colour(H, W, CV_32FC3, cv::Scalar(0, 0, 0));  // RGB
  std::vector<float> cosInc(N, 0), nir(N, 0);
  for (int v = 0; v < H; ++v)
    for (int u = 0; u < W; ++u) {
      const std::size_t i = static_cast<std::size_t>(v) * W + u;
      const int h = hit[i];
      if (h == kHitNone) continue;
      const Vector3d d = C.ray(u, v), p = tbuf[i] * d;
      Rng tex = Rng::stream(texSeed, i);
      Vector3d n, col;
      double shade = 1, spec = 0, rho;
      if (h >= 0 && h < nA) {
        const auto& a = geo.apples[h];
        n = (p - a.centre) / a.radius;
        const double w = blushWeight(a, n);
        col = (1 - w) * a.base + w * a.blush;
        shade = a.illumination * (0.42 + 0.65 * std::max(0.0, n.dot(L)));
        spec = 0.3 * a.illumination * std::pow(std::max(0.0, n.dot((L - d).normalized())), 30) * 255;
        rho = 0.65;
      } else if (h >= nA && h < nA + nL) {
        const auto& l = geo.leaves[h - nA];
        n = (l.axes.transpose() * (l.axes * (p - l.centre)).cwiseQuotient(l.semi.cwiseProduct(l.semi))).normalized();
        col = l.colour;
        shade = l.illumination * (0.45 + 0.55 * std::abs(n.dot(L)));  // thin leaves light both faces
        rho = 0.5;
      } else if (h >= nA + nL) {
        const auto& s = geo.sticks[h - nA - nL];
        n = stickNormal(p, s);
        col = s.colour;
        shade = 0.42 + 0.65 * std::max(0.0, n.dot(L));
        rho = s.nir;
      } else if (h == kHitGround) {
        n = Vector3d(0, -1, 0);
        col = tex.uniform() < 0.5 ? Vector3d(85, 100, 55) : Vector3d(110, 95, 75);  // grass and soil
        shade = 0.8;
        rho = 0.4;
      } else {  // the next row: a dark, mottled wall of leaves
        n = Vector3d(0, 0, -1);
        col = Vector3d(40, 72, 35) * (0.7 + 0.6 * tex.uniform());
        shade = 0.75;
        rho = 0.5;
      }
      const double vig = 1 - 0.22 * (std::pow((u - K.cx) / K.cx, 2) + std::pow((v - K.cy) / K.cy, 2)) / 2;
      const double f = shade * vig * std::exp(0.12 * light.at(u, v)) * (1 + 0.04 * (2 * tex.uniform() - 1));
      cv::Vec3f& c = colour.at<cv::Vec3f>(v, u);
      for (int ch = 0; ch < 3; ++ch) c[ch] = static_cast<float>(col[ch] * f + spec);
      cosInc[i] = static_cast<float>(std::abs(n.dot(d)));
      nir[i] = static_cast<float>(rho);
    }

  // 3. Colour sensor: optics blur, then read and shot noise.
  if (cam.noise && cam.colourBlur) cv::GaussianBlur(colour, colour, cv::Size(3, 3), 0.6);
  SyntheticAppleFrame out;
  out.frame.intrinsics = K;
  out.frame.source = "synth apples seed " + std::to_string(seed);
  out.frame.color.create(H, W, CV_8UC3);
  const std::uint64_t cnSeed = Rng::stream(seed, kColourNoiseStream).next();
  for (int v = 0; v < H; ++v)
    for (int u = 0; u < W; ++u) {
      const std::size_t i = static_cast<std::size_t>(v) * W + u;
      const cv::Vec3f& c = colour.at<cv::Vec3f>(v, u);
      Rng rn = Rng::stream(cnSeed, i);
      cv::Vec3b& o = out.frame.color.at<cv::Vec3b>(v, u);
      for (int ch = 0; ch < 3; ++ch) {
        double x = c[ch];
        if (cam.noise) x += rn.normal() * std::sqrt(cam.colourNoise * cam.colourNoise + 0.05 * std::max(0.0, x));
        o[2 - ch] = static_cast<std::uint8_t>(std::clamp(std::lround(x), 0L, 255L));  // RGB -> BGR
      }
    }

  // 4. Depth (z, not range, as RGB-D cameras report it).
  std::vector<double> z(N, std::numeric_limits<double>::quiet_NaN());
  for (int v = 0; v < H; ++v)
    for (int u = 0; u < W; ++u) {
      const std::size_t i = static_cast<std::size_t>(v) * W + u;
      if (hit[i] != kHitNone) z[i] = tbuf[i] * C.ray(u, v).z();
    }
  std::vector<double> zOut = z;
  if (cam.noise) {
    const std::uint64_t dSeed = Rng::stream(seed, kDepthStream).next();
    const SmoothField field(W, H, std::max(4, W / 80), Rng::stream(seed, kFieldStream + 100));
    std::vector<double> irRow(W);
    for (int v = 0; v < H; ++v) {
      // Registration: the depth camera sits irBaseline to the right; a colour
      // pixel whose point it cannot see (hidden behind a nearer surface in its
      // view, where points shift by fx * b / z) gets no depth.
      std::fill(irRow.begin(), irRow.end(), kInf);
      auto irColumn = [&](int u, double zz) { return static_cast<int>(std::lround(u - K.fx * cam.irBaseline / zz)); };
      for (int u = 0; u < W; ++u) {
        const double zz = z[static_cast<std::size_t>(v) * W + u];
        const int c = std::isfinite(zz) ? irColumn(u, zz) : -1;
        if (c >= 0 && c < W) irRow[c] = std::min(irRow[c], zz);
      }
      for (int u = 0; u < W; ++u) {
        const std::size_t i = static_cast<std::size_t>(v) * W + u;
        const double zz = z[i];
        if (!std::isfinite(zz)) continue;
        Rng rng = Rng::stream(dSeed, i);
        const int c = irColumn(u, zz);
        if (cam.irBaseline > 0 && c >= 0 && c < W && irRow[c] < zz - 0.01 - 0.01 * zz) {
          zOut[i] = kInf;
          continue;
        }
        // Depth edges, judged on the clean depth so artefacts do not cascade.
        double jump = 0, zq = zz;
        const int nu[4] = {u - 1, u + 1, u, u}, nv[4] = {v, v, v - 1, v + 1};
        for (int k = 0; k < 4; ++k) {
          if (nu[k] < 0 || nu[k] >= W || nv[k] < 0 || nv[k] >= H) continue;
          const double q = z[static_cast<std::size_t>(nv[k]) * W + nu[k]];
          if (std::isfinite(q) && std::abs(q - zz) > jump) jump = std::abs(q - zz), zq = q;
        }
        const double e = rng.uniform();
        double zn = zz;
        if (jump > 0.02 + 0.02 * zz) {
          if (e < cam.flyingPixels) zn = zz + rng.uniform(0.15, 0.85) * (zq - zz);
          else if (e < cam.flyingPixels + cam.edgeDropout) zn = kInf;
        }
        // Weak returns: the amplitude falls with reflectance, incidence and z^2.
        const double amp = nir[i] * cosInc[i] / (zz * zz);
        if (rng.uniform() < std::clamp((2 * cam.amplitudeMin - amp) / cam.amplitudeMin, 0.0, 1.0)) zn = kInf;
        if (rng.uniform() < cam.randomDropout) zn = kInf;
        if (std::isfinite(zn)) {
          const double s = cam.depthNoiseAt1m * zn * zn, c2 = std::clamp(cam.correlatedNoise, 0.0, 1.0);
          zn += s * (std::sqrt(1 - c2) * rng.normal() + std::sqrt(c2) * field.at(u, v));
        }
        zOut[i] = zn;
      }
    }
  }
  out.frame.depth.create(H, W, CV_16UC1);
  for (int v = 0; v < H; ++v)
    for (int u = 0; u < W; ++u) {
      const double zz = zOut[static_cast<std::size_t>(v) * W + u];
      const bool ok = std::isfinite(zz) && zz >= cam.minZ && zz <= cam.maxZ;
      out.frame.depth.at<std::uint16_t>(v, u) = ok ? static_cast<std::uint16_t>(std::lround(zz / K.depthUnitM)) : 0;
    }

  // 5. Truth and labels from what the rays hit.
  std::vector<int> visible(nA, 0);
  std::vector<PixelRect> box(nA, PixelRect{W, H, -1, -1});
  for (int v = 0; v < H; ++v)
    for (int u = 0; u < W; ++u) {
      const int h = hit[static_cast<std::size_t>(v) * W + u];
      if (h < 0 || h >= nA) continue;
      ++visible[h];
      PixelRect& b = box[h];
      b.u0 = std::min(b.u0, u), b.v0 = std::min(b.v0, v), b.u1 = std::max(b.u1, u), b.v1 = std::max(b.v1, v);
    }
  std::vector<int> appleLabel(nA, kAppleLabelHiddenApple);
  for (int k = 0; k < nA; ++k) {
    if (visible[k] < cam.minVisiblePixels) continue;
    AppleTruth t = k < static_cast<int>(scene.truth.size()) ? scene.truth[k] : AppleTruth{};
    t.visibility = visible[k] >= cam.fullVisible * disc[k] ? AppleVisibility::Full : AppleVisibility::Partial;
    t.box = ImageBox{box[k].u0 - 0.5, box[k].v0 - 0.5, box[k].u1 + 0.5, box[k].v1 + 0.5};
    out.truth.push_back(t);
    out.visiblePixels.push_back(visible[k]);
    out.discPixels.push_back(disc[k]);
    appleLabel[k] = static_cast<int>(out.truth.size());
  }
  out.labels.create(H, W, CV_32SC1);
  for (int v = 0; v < H; ++v)
    for (int u = 0; u < W; ++u) {
      const int h = hit[static_cast<std::size_t>(v) * W + u];
      int label = kAppleLabelNone;
      if (h >= 0 && h < nA) label = appleLabel[h];
      else if (h >= nA && h < nA + nL) label = kAppleLabelLeaf;
      else if (h >= nA + nL)
        label = geo.sticks[h - nA - nL].kind == Geometry::StickKind::Branch ? kAppleLabelBranch : kAppleLabelTrellis;
      else if (h == kHitGround) label = kAppleLabelGround;
      else if (h == kHitBack) label = kAppleLabelBackRow;
      out.labels.at<int>(v, u) = label;
    }
  return out;
}

SyntheticAppleFrame renderAppleTree(const AppleTreeOptions& options) {
  return renderAppleScene(buildAppleTree(options), options.camera, options.seed);
}

}  // namespace orchard
