// reobserveCloud: what a virtual camera at a pose would see of a loaded cloud.
// Points carry no surfaces, so each is splatted into a depth buffer as a disc
// about as wide as the gap to its neighbours (oriented along the local surface
// where there is one); the nearest splat per pixel is the visible surface, and
// points well behind it (behind a trunk, say) vanish.
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "framework/rng.h"
#include "synth/cloud_surfels.h"
#include "synth/orchard_builder.h"
#include "synth/orchard_scene.h"
#include "synth/sensor_effects.h"

namespace orchard {

using namespace synth;

namespace {

constexpr double kPi = 3.14159265358979323846;

}  // namespace

Eigen::Isometry3d sensorToWorld(const SensorPose& pose, bool opticalFrame) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  // Heading about z, then pitch down = rotation about the body's +y.
  Eigen::Matrix3d r = (Eigen::AngleAxisd(pose.yawDeg * kPi / 180, Eigen::Vector3d::UnitZ()) *
                       Eigen::AngleAxisd(pose.pitchDeg * kPi / 180, Eigen::Vector3d::UnitY()))
                          .toRotationMatrix();
  if (opticalFrame) r = r * opticalToBodyRotation();
  t.linear() = r;
  t.translation() = Eigen::Vector3d(pose.x, pose.y, pose.z);
  return t;
}

PointCloud reobserveCloud(const PointCloud& world, const SensorPose& pose, const VirtualCamera& cam,
                          std::uint64_t seed) {
  validateCamera(cam);
  const Pinhole pin = Pinhole::of(cam);
  const int W = cam.width, H = cam.height;
  const Eigen::Isometry3d worldToBody = sensorToWorld(pose, false).inverse();
  const double reach = 1.15 * cam.maxRange + 0.5;
  constexpr double kMaxSplat = 40;  // px; caps the cost of very near points

  // Points in front of the camera whose splat can touch the image.
  std::vector<Eigen::Vector3d> body;
  std::vector<std::uint32_t> source;
  for (std::size_t i = 0; i < world.points.size(); ++i) {
    const Eigen::Vector3f& p = world.points[i];
    if (!p.allFinite()) continue;
    const Eigen::Vector3d b = worldToBody * p.cast<double>();
    if (b.x() < 0.05 || b.norm() > reach) continue;
    const double u = pin.cx - pin.fx * b.y() / b.x(), v = pin.cy - pin.fy * b.z() / b.x();
    if (u < -kMaxSplat || u > W + kMaxSplat || v < -kMaxSplat || v > H + kMaxSplat) continue;
    body.push_back(b);
    source.push_back(static_cast<std::uint32_t>(i));
  }
  // Spacing and normals are properties of the cloud, not the frame: rotations
  // keep them, so the body coordinates serve.
  const Surfels surf = estimateSurfels(body);

  // Splat: discs of radius 0.875 spacing, keeping the nearest depth per pixel.
  // On a square lattice no place is farther than 0.71 spacing from a point; the
  // margin covers irregular sampling. (Tuned against ray tracing: re-observing
  // thinned ideal scans of a synthetic orchard, 0.875 let 0.5-0.7 % of points be
  // seen through surfaces and found 84-89 % of the visible ground; 0.75 leaked
  // at wall bases, 1.0 hid far ground.) A disc with a normal
  // takes, at each pixel, the depth where the pixel's ray meets its plane, so a
  // surface seen at grazing incidence (far ground) stays one surface instead of
  // a staircase of camera-facing discs hiding its own points. The plane depth
  // is kept within 4 spacings of the point: at grazing incidence small normal
  // errors would otherwise throw it metres off.
  const float inf = std::numeric_limits<float>::infinity();
  std::vector<float> zbuf(static_cast<std::size_t>(W) * H, inf);
  std::vector<double> pu(body.size()), pv(body.size());
  for (std::size_t k = 0; k < body.size(); ++k) {
    const Eigen::Vector3d po = bodyToOptical(body[k]);
    const double z = po.z(), u = pin.cx + pin.fx * po.x() / z, v = pin.cy + pin.fy * po.y() / z;
    pu[k] = u;
    pv[k] = v;
    const double sp = surf.spacing[k];
    const Eigen::Vector3d n = bodyToOptical(Eigen::Vector3d(surf.normal[k].cast<double>()));
    // Incidence cosine at the point; below 0.02 (1 degree) the plane is edge-on.
    const double cosInc = std::abs(n.dot(po)) / po.norm();
    const bool oriented = cosInc >= 0.02;
    const double maxDev = std::min(4 * sp, 1.5 * sp / std::max(cosInc, 0.02)), np = n.dot(po);
    const double rho = std::clamp(0.875 * sp * pin.fx / z, 0.5, kMaxSplat);
    const int u0 = std::max(0, static_cast<int>(std::floor(u - rho))),
              u1 = std::min(W - 1, static_cast<int>(std::floor(u + rho)));
    const int v0 = std::max(0, static_cast<int>(std::floor(v - rho))),
              v1 = std::min(H - 1, static_cast<int>(std::floor(v + rho)));
    const int cu = static_cast<int>(std::floor(u)), cv = static_cast<int>(std::floor(v));
    for (int y = v0; y <= v1; ++y) {
      for (int x = u0; x <= u1; ++x) {
        const double du = x + 0.5 - u, dv = y + 0.5 - v;
        if (du * du + dv * dv > rho * rho && !(x == cu && y == cv)) continue;
        double d = z;
        if (oriented) {
          // Ray (rx, ry, 1) meets the plane n.(X - P) = 0 at depth n.P / n.r.
          const Eigen::Vector3d r((x + 0.5 - pin.cx) / pin.fx, (y + 0.5 - pin.cy) / pin.fy, 1);
          const double nr = n.dot(r);
          if (std::abs(nr) > 1e-9) d = std::clamp(np / nr, z - maxDev, z + maxDev);
        }
        float& zb = zbuf[static_cast<std::size_t>(y) * W + x];
        zb = std::min(zb, static_cast<float>(d));
      }
    }
  }

  // A point is visible if it is within a tolerance of the nearest surface at
  // its own pixel: 3 cm (scan noise), one spacing (plane errors of a disc on
  // curved bark), and 2 % of the depth (at grazing incidence, surface relief
  // and normal errors let a surface's nearer discs pass in front of its own
  // points). At 2-10 m that is 0.1-0.3 m: at most a sliver of ground right
  // behind a trunk survives and its shadow stays. Each pixel keeps its nearest
  // visible point, as a camera returns one depth per pixel.
  std::vector<int> chosen(static_cast<std::size_t>(W) * H, -1);
  for (std::size_t k = 0; k < body.size(); ++k) {
    const int x = static_cast<int>(std::floor(pu[k])), y = static_cast<int>(std::floor(pv[k]));
    if (x < 0 || x >= W || y < 0 || y >= H) continue;
    const std::size_t pix = static_cast<std::size_t>(y) * W + x;
    const double z = body[k].x(), tol = 0.03 + surf.spacing[k] + 0.02 * z;
    if (z > zbuf[pix] + tol) continue;
    if (chosen[pix] < 0 || z < body[static_cast<std::size_t>(chosen[pix])].x())
      chosen[pix] = static_cast<int>(k);
  }

  RangeImage img;
  img.resize(W, H);
  for (std::size_t pix = 0; pix < chosen.size(); ++pix) {
    if (chosen[pix] < 0) continue;
    const Eigen::Vector3d& b = body[static_cast<std::size_t>(chosen[pix])];
    const double r = b.norm();
    img.range[pix] = static_cast<float>(r);
    img.dir[pix] = (b / r).cast<float>();
  }
  applyStereoEffects(img, cam, Rng::stream(seed, 12).next());

  PointCloud out = rangeImageToCloud(img, cam.opticalFrame);
  out.source = (world.source.empty() ? std::string("cloud") : world.source) + " reobserved";
  const bool rgb = world.rgb.size() == world.points.size() && world.hasColor();
  const bool inten = world.intensity.size() == world.points.size() && world.hasIntensity();
  if (rgb) out.rgb.assign(chosen.size(), 0);
  if (inten) out.intensity.assign(chosen.size(), 0.0f);
  for (std::size_t pix = 0; pix < chosen.size(); ++pix) {
    if (chosen[pix] < 0 || !std::isfinite(img.range[pix])) continue;
    const std::uint32_t src = source[static_cast<std::size_t>(chosen[pix])];
    if (rgb) out.rgb[pix] = world.rgb[src];
    if (inten) out.intensity[pix] = world.intensity[src];
  }
  return out;
}

}  // namespace orchard
