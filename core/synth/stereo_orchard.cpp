// renderStereoOrchard: the orchard world of renderOrchard, traced from two
// cameras and shaded, plus the truth traced on the rectified grids.
#include "synth/stereo_orchard.h"

#include <algorithm>
#include <cmath>
#include <opencv2/calib3d.hpp>
#include <vector>

#include "framework/errors.h"
#include "framework/parallel_for.h"
#include "framework/rng.h"
#include "synth/orchard_builder.h"
#include "synth/scene_geometry.h"
#include "synth/sensor_effects.h"
#include "synth/stereo_textures.h"

namespace orchard {

using namespace synth;

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180;

// A pinhole view: OpenCV intrinsics and the rotation from its optical axes
// (x right, y down, z forward) to the world.
struct View {
  Eigen::Vector3d centre{0, 0, 0};
  Eigen::Matrix3d opticalToWorld = Eigen::Matrix3d::Identity();
  double f = 1, cx = 0, cy = 0;
  int width = 0, height = 0;
  // Unnormalised optical ray of pixel (u, v): z = 1, so depth = t / |ray|.
  Eigen::Vector3d opticalRay(int u, int v) const { return {(u - cx) / f, (v - cy) / f, 1.0}; }
};

struct PixelHit {
  double t = 0;                 // distance along the unit ray; 0 with part None
  double depth = 0;             // along the view's optical axis
  SynthLabel part = SynthLabel::None;
  int prim = -1;
  Eigen::Vector3d point{0, 0, 0}, dir{0, 0, 0};  // world
};

// Every pixel of a view traced once. A pixel's stochastic draws depend on its
// index and the stream only, so the result does not depend on the threads.
std::vector<PixelHit> traceView(const OrchardWorld& world, const View& view, std::uint64_t seed) {
  std::vector<PixelHit> hits(static_cast<std::size_t>(view.width) * view.height);
  parallelFor(cv::Range(0, view.height), [&](const cv::Range& rows) {
    TraceScratch scratch;
    for (int v = rows.start; v < rows.end; ++v)
      for (int u = 0; u < view.width; ++u) {
        const std::size_t i = static_cast<std::size_t>(v) * view.width + u;
        const Eigen::Vector3d ro = view.opticalRay(u, v);
        const double norm = ro.norm();
        PixelHit& h = hits[i];
        h.dir = view.opticalToWorld * (ro / norm);
        const Hit hit = world.scene.trace(Ray{view.centre, h.dir}, world.reach, Rng::stream(seed, i).next(), scratch);
        if (hit.part == SynthLabel::None) continue;
        h.t = hit.t;
        h.depth = hit.t / norm;
        h.part = hit.part;
        h.prim = hit.prim;
        h.point = view.centre + hit.t * h.dir;
      }
  });
  return hits;
}

// Unit surface normal at a hit, facing the ray. Volumes (leaves, grass) have
// no surface: they face the viewer.
Eigen::Vector3d normalAt(const OrchardWorld& world, const PixelHit& h) {
  if (h.prim < 0) {
    const Terrain& g = world.scene.terrain;
    const double e = 0.05, x = h.point.x(), y = h.point.y();
    const double dx = (g.height(x + e, y) - g.height(x - e, y)) / (2 * e);
    const double dy = (g.height(x, y + e) - g.height(x, y - e)) / (2 * e);
    return Eigen::Vector3d(-dx, -dy, 1).normalized();
  }
  const Primitive& p = world.scene.prims[h.prim];
  if (p.density > 0) return -h.dir;
  Eigen::Vector3d n = -h.dir;
  switch (p.shape) {
    case Primitive::Shape::Capsule: {
      const Eigen::Vector3d ab = p.p1 - p.p0;
      const double s = std::clamp((h.point - p.p0).dot(ab) / std::max(ab.squaredNorm(), 1e-12), 0.0, 1.0);
      n = h.point - (p.p0 + s * ab);
      break;
    }
    case Primitive::Shape::Ellipsoid:
      n = (h.point - p.p0).cwiseQuotient(p.size.cwiseProduct(p.size));
      break;
    case Primitive::Shape::Box: {
      const double c = std::cos(p.yaw), s = std::sin(p.yaw);
      const Eigen::Vector3d o = h.point - p.p0;
      const Eigen::Vector3d l(c * o.x() + s * o.y(), -s * o.x() + c * o.y(), o.z());
      int k = 0;
      for (int j = 1; j < 3; ++j)
        if (std::abs(l[j]) / p.size[j] > std::abs(l[k]) / p.size[k]) k = j;
      Eigen::Vector3d nl = Eigen::Vector3d::Zero();
      nl[k] = l[k] >= 0 ? 1 : -1;
      n = Eigen::Vector3d(c * nl.x() - s * nl.y(), s * nl.x() + c * nl.y(), nl.z());
      break;
    }
    case Primitive::Shape::Column: break;
  }
  if (n.squaredNorm() < 1e-18) return -h.dir;
  n.normalize();
  return n.dot(h.dir) > 0 ? -n : n;
}

// Whether the sun reaches a hit. (The volumes are voxels here, so the shade
// a canopy casts is the same for both cameras.)
bool sunlit(const OrchardWorld& world, const PixelHit& h, const Eigen::Vector3d& n, const Eigen::Vector3d& sun,
            TraceScratch& scratch) {
  if (n.dot(sun) <= 0) return false;
  const Ray ray{h.point + 0.003 * n, sun};
  return world.scene.trace(ray, 30.0, 0, scratch).part == SynthLabel::None;
}

cv::Mat shadeView(const OrchardWorld& world, const View& view, const std::vector<PixelHit>& hits,
                  const StereoRig& rig, double gain, std::uint64_t noiseSeed) {
  const double az = rig.sunAzimuthDeg * kDeg, el = rig.sunElevationDeg * kDeg;
  const Eigen::Vector3d sun(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el));
  const Eigen::Vector3d up = world.scene.terrain.planeNormal();
  cv::Mat img(view.height, view.width, CV_8UC3);
  parallelFor(cv::Range(0, view.height), [&](const cv::Range& rows) {
    TraceScratch scratch;
    for (int v = rows.start; v < rows.end; ++v) {
      Rng noise = Rng::stream(noiseSeed, static_cast<std::uint64_t>(v));
      for (int u = 0; u < view.width; ++u) {
        const PixelHit& h = hits[static_cast<std::size_t>(v) * view.width + u];
        Eigen::Vector3d rgb;
        if (h.part == SynthLabel::None) {
          rgb = h.dir.dot(up) >= 0 ? skyColour(h.dir) : hazeColour();
        } else {
          // The pixel's footprint on the surface, for the textures' filtering.
          const double footprint = h.t / view.f;
          const std::uint32_t base = h.prim < 0 ? kSoilColour : world.scene.prims[h.prim].color;
          const Eigen::Vector3d albedo = surfaceAlbedo(h.part, base, h.point, footprint);
          const Eigen::Vector3d n = normalAt(world, h);
          const double direct = sunlit(world, h, n, sun, scratch) ? n.dot(sun) : 0.0;
          rgb = albedo * (kAmbient + kSunStrength * direct);
        }
        cv::Vec3b& px = img.at<cv::Vec3b>(v, u);
        for (int c = 0; c < 3; ++c) {
          const double value = 255.0 * gain * rgb[2 - c] + rig.noiseSigma * noise.normal();
          px[c] = cv::saturate_cast<std::uint8_t>(value);
        }
      }
    }
  });
  return img;
}

void truthOfView(const View& view, const std::vector<PixelHit>& hits, double focal, double baseline,
                 cv::Mat& disparity, cv::Mat* depth, cv::Mat& mask, cv::Mat* labels) {
  disparity.create(view.height, view.width, CV_32F);
  if (depth) depth->create(view.height, view.width, CV_32F);
  if (labels) labels->create(view.height, view.width, CV_8U);
  mask = cv::Mat::zeros(view.height, view.width, CV_8U);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (int v = 0; v < view.height; ++v)
    for (int u = 0; u < view.width; ++u) {
      const PixelHit& h = hits[static_cast<std::size_t>(v) * view.width + u];
      float d = nan, z = nan;
      // The sky (at infinity) and ground beyond the traced reach have no
      // truth, as in the stereo benchmarks: a matcher is not asked for them.
      if (h.part != SynthLabel::None) {
        z = static_cast<float>(h.depth);
        d = static_cast<float>(focal * baseline / h.depth);
      }
      disparity.at<float>(v, u) = d;
      if (depth) depth->at<float>(v, u) = z;
      if (h.part == SynthLabel::Trunk) mask.at<std::uint8_t>(v, u) = 255;
      if (labels) labels->at<std::uint8_t>(v, u) = static_cast<std::uint8_t>(h.part);
    }
}

// Rotation of the right camera's optical axes in the left camera's: roll
// about z, pitch about x, yaw about y.
Eigen::Matrix3d misalignment(const StereoRig& rig) {
  return (Eigen::AngleAxisd(rig.yawDeg * kDeg, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(rig.pitchDeg * kDeg, Eigen::Vector3d::UnitX()) *
          Eigen::AngleAxisd(rig.rollDeg * kDeg, Eigen::Vector3d::UnitZ()))
      .toRotationMatrix();
}

cv::Matx33d toCv(const Eigen::Matrix3d& m) {
  cv::Matx33d out;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) out(r, c) = m(r, c);
  return out;
}
Eigen::Matrix3d toEigen(const cv::Mat& m) {
  Eigen::Matrix3d out;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) out(r, c) = m.at<double>(r, c);
  return out;
}

}  // namespace

StereoRig StereoRig::zed() { return StereoRig{}; }

StereoRig StereoRig::homeBuilt() {
  StereoRig r;
  r.baseline = 0.20;
  r.rollDeg = 0.4;
  r.pitchDeg = -0.3;
  r.yawDeg = 0.5;
  r.offsetDown = 0.002;
  r.offsetForward = -0.003;
  r.rightGain = 1.05;
  return r;
}

StereoOrchardFrame renderStereoOrchard(const OrchardSceneOptions& options, const StereoRig& rig) {
  if (options.camera.spinning)
    throw ParamError("stereo: a spinning LiDAR records no stereo images; choose a camera sensor (zed, d435, ...)");
  if (!(rig.baseline > 0.01 && rig.baseline < 2)) throw ParamError("baseline: " + std::to_string(rig.baseline) + " m is outside 0.01-2 m");
  StereoOrchardFrame out;
  out.scene = renderOrchard(options);
  OrchardWorld world = buildOrchardWorld(options);
  // Leaves and grass as fixed 2 cm voxels, so that both cameras see the
  // same ones (a leaf is a few centimetres).
  world.scene.volumeVoxel = 0.02;
  world.scene.volumeSeed = Rng::stream(options.seed, kStereoVoxelStream).next();
  const Pinhole pin = Pinhole::of(options.camera);
  const int W = pin.width, H = pin.height;
  // OpenCV puts pixel centres on integers; Pinhole puts them at +0.5.
  View left;
  left.centre = world.rig.centre;
  left.opticalToWorld = world.rig.bodyToWorld * opticalToBodyRotation();
  left.f = pin.fx, left.cx = pin.cx - 0.5, left.cy = pin.cy - 0.5;
  left.width = W, left.height = H;

  const Eigen::Matrix3d Rm = misalignment(rig);
  const Eigen::Vector3d rightCentreOptical(rig.baseline, rig.offsetDown, rig.offsetForward);
  View right = left;
  right.centre = left.centre + left.opticalToWorld * rightCentreOptical;
  right.opticalToWorld = left.opticalToWorld * Rm;

  out.K = cv::Matx33d(left.f, 0, left.cx, 0, left.f, left.cy, 0, 0, 1);
  out.R = toCv(Rm.transpose());
  const Eigen::Vector3d T = -Rm.transpose() * rightCentreOptical;
  out.T = cv::Vec3d(T.x(), T.y(), T.z());

  // (The voxels make the volumes' draws; no ray draws on its own.)
  const std::uint64_t traceSeed = 0, rightSeed = 0;
  const std::vector<PixelHit> leftHits = traceView(world, left, traceSeed);
  const std::vector<PixelHit> rightHits = traceView(world, right, rightSeed);
  const std::uint64_t noiseSeed = Rng::stream(options.seed, kStereoNoiseStream).next();
  out.left = shadeView(world, left, leftHits, rig, 1.0, noiseSeed);
  out.right = shadeView(world, right, rightHits, rig, rig.rightGain, noiseSeed + 1);

  // The rectified views the truth lies on.
  View rectLeft = left, rectRight = right;
  out.focal = left.f, out.cx = left.cx, out.cy = left.cy, out.rectBaseline = rig.baseline;
  if (!rig.rectified()) {
    cv::Mat R1, R2, P1, P2, Q;
    const cv::Mat K(out.K), D = cv::Mat::zeros(1, 5, CV_64F), R(out.R), Tm(out.T);
    cv::stereoRectify(K, D, K, D, cv::Size(W, H), R, Tm, R1, R2, P1, P2, Q, cv::CALIB_ZERO_DISPARITY, 0,
                      cv::Size(W, H));
    out.R1 = cv::Matx33d(R1);
    out.focal = P1.at<double>(0, 0), out.cx = P1.at<double>(0, 2), out.cy = P1.at<double>(1, 2);
    out.rectBaseline = -P2.at<double>(0, 3) / P2.at<double>(0, 0);
    for (View* v : {&rectLeft, &rectRight}) v->f = out.focal, v->cx = out.cx, v->cy = out.cy;
    // R1 takes left-optical to rectified-left axes; R2 right-optical to rectified-right.
    rectLeft.opticalToWorld = left.opticalToWorld * toEigen(R1).transpose();
    rectRight.opticalToWorld = right.opticalToWorld * toEigen(R2).transpose();
  }
  const bool same = rig.rectified();
  const std::vector<PixelHit> rectLeftHits = same ? std::vector<PixelHit>() : traceView(world, rectLeft, traceSeed);
  const std::vector<PixelHit> rectRightHits = same ? std::vector<PixelHit>() : traceView(world, rectRight, rightSeed);
  truthOfView(rectLeft, same ? leftHits : rectLeftHits, out.focal, out.rectBaseline, out.disparity, &out.depth,
              out.trunkMask, &out.labels);
  truthOfView(rectRight, same ? rightHits : rectRightHits, out.focal, out.rectBaseline, out.rightDisparity,
              nullptr, out.rightTrunkMask, nullptr);
  return out;
}

}  // namespace orchard
