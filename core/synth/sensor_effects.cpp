#include "synth/sensor_effects.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "framework/rng.h"
#include "synth/smooth_field.h"

namespace orchard::synth {

namespace {

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
constexpr double kPi = 3.14159265358979323846;

// Independent random streams per effect, each indexed by pixel, so every
// effect's draws stay the same when another effect is switched off.
enum : std::uint64_t {
  kFlyStream = 1,
  kNoiseStream = 2,
  kDropStream = 3,
  kBlobStream = 4,
  kFieldStream = 5
};

}  // namespace

Pinhole Pinhole::of(const VirtualCamera& c) {
  Pinhole p;
  p.width = c.width;
  p.height = c.height;
  p.fx = p.fy = 0.5 * c.width / std::tan(0.5 * c.hfovDeg * kPi / 180);
  p.cx = 0.5 * c.width;
  p.cy = 0.5 * c.height;
  return p;
}

Eigen::Vector3d Pinhole::rayBody(int u, int v) const { return rayAt(u + 0.5, v + 0.5).normalized(); }

Eigen::Vector3d azimuthElevationRay(double azimuthDeg, double elevationDeg) {
  const double az = azimuthDeg * kPi / 180, el = elevationDeg * kPi / 180;
  return {std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el)};
}

SensorRays SensorRays::of(const VirtualCamera& c) {
  SensorRays r;
  r.width = c.width;
  r.height = c.height;
  r.spinning = c.spinning;
  if (!c.spinning) {
    r.pinhole = Pinhole::of(c);
    return r;
  }
  r.azimuthStepDeg = c.hfovDeg / c.width;
  r.azimuthTopDeg = 0.5 * c.hfovDeg;
  r.beamTopDeg = c.beamHighDeg;
  r.beamStepDeg = c.height > 1 ? (c.beamHighDeg - c.beamLowDeg) / (c.height - 1) : 0;
  return r;
}

Eigen::Vector3d SensorRays::rayBody(int u, int v) const {
  if (!spinning) return pinhole.rayBody(u, v);
  return azimuthElevationRay(azimuthTopDeg - (u + 0.5) * azimuthStepDeg, beamTopDeg - v * beamStepDeg);
}

double SensorRays::rowAngle() const { return spinning ? beamStepDeg * kPi / 180 : 1.0 / pinhole.fy; }

Eigen::Matrix3d opticalToBodyRotation() {
  Eigen::Matrix3d m;
  // body x = optical z, body y = -optical x, body z = -optical y
  m << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  return m;
}

void RangeImage::resize(int w, int h) {
  width = w;
  height = h;
  range.assign(static_cast<std::size_t>(w) * h, kNaN);
  dir.assign(static_cast<std::size_t>(w) * h, Eigen::Vector3f::Zero());
}

void applyStereoEffects(RangeImage& img, const VirtualCamera& cam, std::uint64_t seed) {
  const int W = img.width, H = img.height;
  const std::vector<float> clean = img.range;
  std::vector<float>& out = img.range;
  const std::uint64_t flySeed = Rng::stream(seed, kFlyStream).next();
  const std::uint64_t noiseSeed = Rng::stream(seed, kNoiseStream).next();
  const std::uint64_t dropSeed = Rng::stream(seed, kDropStream).next();

  // Flying pixels: stereo matching windows straddling a depth jump return a
  // depth in between (a LiDAR's beam footprint straddling one, a mixed
  // return). Decided on the clean ranges so they do not cascade.
  const double pixelAngle = SensorRays::of(cam).rowAngle();
  if (cam.flyingPixels > 0) {
    for (int v = 0; v < H; ++v) {
      for (int u = 0; u < W; ++u) {
        const std::size_t i = static_cast<std::size_t>(v) * W + u;
        const float rp = clean[i];
        if (!std::isfinite(rp)) continue;
        float best = 0, rq = rp;
        const int nu[4] = {u - 1, u + 1, u, u}, nv[4] = {v, v, v - 1, v + 1};
        for (int k = 0; k < 4; ++k) {
          if (nu[k] < 0 || nu[k] >= W || nv[k] < 0 || nv[k] >= H) continue;
          const float q = clean[static_cast<std::size_t>(nv[k]) * W + nu[k]];
          if (std::isfinite(q) && std::abs(q - rp) > best) {
            best = std::abs(q - rp);
            rq = q;
          }
        }
        // A jump is larger than the step between neighbouring ground pixels,
        // r^2 * pixelAngle / cameraHeight (0.6 m at 20 m for a 1 m high camera
        // at 720p); 1.5 r^2 * pixelAngle keeps ground below it down to 0.7 m.
        const double rmin = std::min(rp, rq);
        if (best <= 0.25 + std::max(0.04 * rmin, 1.5 * rmin * rmin * pixelAngle)) continue;
        Rng fly = Rng::stream(flySeed, i);
        if (fly.uniform() < cam.flyingPixels)
          out[i] = static_cast<float>(rp + fly.uniform(0.15, 0.85) * (rq - rp));
      }
    }
  }

  const SmoothField field(W, H, std::max(4, W / 64), Rng::stream(seed, kFieldStream));
  const double rho = std::clamp(cam.correlatedNoise, 0.0, 1.0);
  const double white = std::sqrt(1 - rho), smooth = std::sqrt(rho);
  for (int v = 0; v < H; ++v) {
    for (int u = 0; u < W; ++u) {
      const std::size_t i = static_cast<std::size_t>(v) * W + u;
      const double r = out[i];
      if (!std::isfinite(r)) continue;
      Rng drop = Rng::stream(dropSeed, i);
      const double p =
          cam.dropoutNear + (cam.dropoutFar - cam.dropoutNear) * std::min(r / cam.maxRange, 1.0);
      if (drop.uniform() < p) {
        out[i] = kNaN;
        continue;
      }
      double m = r;
      if (cam.noiseCoeff > 0 || cam.noiseFloor > 0) {
        Rng noise = Rng::stream(noiseSeed, i);
        const double sigma = std::hypot(cam.noiseFloor, cam.noiseCoeff * r * r);
        m += sigma * (white * noise.normal() + smooth * field.at(u, v));
      }
      out[i] = (m > cam.maxRange || m < 0.05) ? kNaN : static_cast<float>(m);
    }
  }

  // Textureless patches: elliptic holes anywhere in the image.
  Rng blob = Rng::stream(seed, kBlobStream);
  for (int b = 0; b < cam.dropoutBlobs; ++b) {
    const double cu = blob.uniform(0, W), cv = blob.uniform(0, H);
    const double a = blob.uniform(0.01, 0.035) * W, bb = a * blob.uniform(0.4, 1.0);
    const double ang = blob.uniform(0, kPi), ca = std::cos(ang), sa = std::sin(ang);
    const int u0 = std::max(0, static_cast<int>(cu - a)), u1 = std::min(W - 1, static_cast<int>(cu + a));
    const int v0 = std::max(0, static_cast<int>(cv - a)), v1 = std::min(H - 1, static_cast<int>(cv + a));
    for (int v = v0; v <= v1; ++v) {
      for (int u = u0; u <= u1; ++u) {
        const double du = u + 0.5 - cu, dv = v + 0.5 - cv;
        const double x = (ca * du + sa * dv) / a, y = (-sa * du + ca * dv) / bb;
        if (x * x + y * y <= 1) out[static_cast<std::size_t>(v) * W + u] = kNaN;
      }
    }
  }
}

PointCloud rangeImageToCloud(const RangeImage& img, bool opticalFrame) {
  PointCloud c;
  const std::size_t n = img.range.size();
  c.points.resize(n);
  const Eigen::Vector3f nan(kNaN, kNaN, kNaN);
  for (std::size_t i = 0; i < n; ++i) {
    const float r = img.range[i];
    if (!std::isfinite(r)) {
      c.points[i] = nan;
      continue;
    }
    const Eigen::Vector3f b = img.dir[i] * r;
    c.points[i] = opticalFrame ? bodyToOptical(b) : b;
  }
  c.width = static_cast<std::uint32_t>(img.width);
  c.height = static_cast<std::uint32_t>(img.height);
  return c;
}

}  // namespace orchard::synth
